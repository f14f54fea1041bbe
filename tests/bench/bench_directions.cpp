// Per-direction benchmark (not a test: prints times, never asserts them). What one more push
// direction costs on a complex that is already built, stage by stage, on one thread (the
// cores' share of a run of several directions), so that changes to the per-direction work
// can be measured apart from the sampling and triangulation, whose times on a shared machine
// vary by more than a direction costs.
//   bench_directions <complex.h5> [directions = 5] [repeats = 3]
// The complex file is a run's (ebcs-synthesize --mode push leaves one in its folder). Each
// direction runs as the pipeline runs it: values, escape carving, union-find and cages, with
// the complex's certified walls (with its finite candidates) and centroid tests shared by the
// directions as a run shares them (their one-off cost printed apart). Best of `repeats` for
// each direction.
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/cages/centroid_tests.h"
#include "common/cages/escape_carving.h"
#include "common/collision/scene_checker.h"
#include "common/io/complex_file.h"
#include "common/persistence/persistence.h"
#include "common/util/huge_pages.h"
#include "pipelines/synthesize/synthesize.h"
#include "stages/filtration/filtration_stage.h"
#include "stages/persistence/persistence_stage.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  ebcs::relaunch_with_huge_pages(argv);
  using namespace ebcs;
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_directions <complex.h5> [directions=5] [repeats=3]\n");
    return 2;
  }
  const int m = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  const ComplexFile c = read_complex(argv[1]);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  std::printf("bench_directions: %s, %zu tetrahedra, %d push directions, one thread, best of %d\n",
              argv[1], c.complex.num_tetrahedra(), m, repeats);

  auto t0 = Clock::now();
  const WholeInCollision walls = complex_walls(c);
  const FiniteCandidates candidates = finite_candidates(c.complex, &walls);
  const double t_walls = since(t0);
  const auto checker = make_scene_checker(c.geometry, complex_depth_backend(c));
  SynthesizeOptions so;
  so.mode = ForceMode::kPush;
  so.directions = m;
  const std::vector<double> angles = synthesis_angles(so);
  PersistenceStageOptions po;
  po.push = true;
  po = resolved_persistence_options(po, c.geometry.rho, kDefaultForceBound);

  // Time per direction and stage, best of the repeats; each repeat starts with fresh centroid
  // tests, so that the first direction pays for them as in a run.
  std::vector<std::array<double, 4>> best(size_t(m), {1e300, 1e300, 1e300, 1e300});
  for (int r = 0; r < repeats; ++r) {
    const CentroidTests centroids(c.complex, *checker);
    for (int k = 0; k < m; ++k) {
      FiltrationStageOptions fo;
      fo.angles_deg = {angles[size_t(k)]};
      fo.walls = &walls;
      fo.candidates = &candidates;
      fo.centroid_tests = &centroids;
      const FiltrationFile ff = run_filtration_stage(c, fo);
      const double carving = ff.timings.at("carving");
      const double values = ff.timings.at("filtration") - carving;
      PersistenceStageOptions p = po;
      p.centroid_tests = &centroids;
      std::map<std::string, double> timings;
      run_persistence_direction(c, ff.directions[0], *checker, p, &timings);
      const std::array<double, 4> got = {values, carving, timings["persistence_union_find"],
                                         timings["cages"]};
      for (int s = 0; s < 4; ++s)
        best[size_t(k)][size_t(s)] = std::min(best[size_t(k)][size_t(s)], got[size_t(s)]);
    }
  }
  std::printf(
      "  certified walls and finite candidates (once per complex): %.3f s (%lld edges, %lld "
      "triangles, %lld "
      "tetrahedra)\n",
      t_walls, (long long)walls.edges, (long long)walls.triangles, (long long)walls.tetrahedra);
  std::printf("  %-10s %8s %8s %8s %8s %8s\n", "direction", "values", "carving", "u-find", "cages",
              "total");
  double first = 0, rest = 0;
  for (int k = 0; k < m; ++k) {
    const auto& b = best[size_t(k)];
    const double total = b[0] + b[1] + b[2] + b[3];
    (k == 0 ? first : rest) += total;
    std::printf("  %-10g %8.3f %8.3f %8.3f %8.3f %8.3f\n", angles[size_t(k)], b[0], b[1], b[2],
                b[3], total);
  }
  if (m > 1)
    std::printf("  the first direction %.3f s, each further one %.3f s on average (%.2fx)\n", first,
                rest / (m - 1), rest / (m - 1) / first);
  return 0;
}
