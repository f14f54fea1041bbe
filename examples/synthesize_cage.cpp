// A small program on the installed ebcs library (docs/install.md): synthesizes a cage for a
// part in a gripper under gravity and prints the best one. It calls the stages as library
// functions, in memory, without writing any file:
//   sample -> triangulate (periodic weighted alpha complex) -> filtration -> persistence.
// Usage: ebcs_example_synthesize_cage PART.wkt GRIPPER.wkt [samples=5000] [direction_deg=90]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "stages/filtration/filtration_stage.h"
#include "stages/persistence/persistence_stage.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s PART.wkt GRIPPER.wkt [samples=5000] [direction_deg=90]\n",
                 argv[0]);
    return 2;
  }
  try {
    ebcs::SampleStageOptions so;
    so.part_file = argv[1];
    so.gripper_file = argv[2];
    so.samples = argc > 3 ? std::atoll(argv[3]) : 5000;
    const double direction = argc > 4 ? std::atof(argv[4]) : 90.0;

    const ebcs::SampleSet samples = ebcs::run_sample_stage(so);
    const ebcs::ComplexFile complex =
        ebcs::run_triangulate_stage(samples, ebcs::TriangulateStageOptions{});
    ebcs::FiltrationStageOptions fo;
    fo.angles_deg = {direction};
    const ebcs::FiltrationFile filtration = ebcs::run_filtration_stage(complex, fo);
    const auto checker = ebcs::make_checker(complex.geometry);
    const ebcs::DirectionCages d = ebcs::run_persistence_direction(
        complex, filtration.directions.at(0), *checker, ebcs::PersistenceStageOptions{});

    std::printf("samples %zu, tetrahedra %zu, direction %g deg, H2 pairs %zu, cages %zu\n",
                samples.size(), complex.complex.num_tetrahedra(), d.angle_deg, d.pairs.size(),
                d.cages.size());
    if (d.cages.empty()) {
      std::printf("no cage (raise the samples)\n");
      return 0;
    }
    const ebcs::Cage& c = d.cages.front();
    std::printf("best cage: x %.4f y %.4f theta %.4f escape energy %s\n", c.pose.x, c.pose.y,
                c.pose.theta,
                std::isinf(c.escape_energy) ? "inf" : std::to_string(c.escape_energy).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
