// ebcs-triangulate: the lifted, periodic weighted alpha complex of a samples file.
#include <iostream>

#include "common/io/output_folder.h"
#include "common/util/cli.h"
#include "common/util/progress.h"
#include "stages/triangulate/triangulate_stage.h"

int main(int argc, char** argv) {
  CLI::App app{"Build the periodic weighted Delaunay triangulation and its alpha complex",
               "ebcs-triangulate"};
  ebcs::CommonOptions common;
  ebcs::add_common_options(app, common);
  ebcs::TriangulateStageOptions o;
  std::string in, out;
  ebcs::path_option(app, app.add_option("samples", in, "Samples file from ebcs-sample"))
      ->required();
  ebcs::path_option(app, app.add_option("-o,--output", out, "Output complex file (.h5)"))
      ->required();
  ebcs::number_option(
      app.add_option("--initial-padding", o.complex.initial_padding_fraction,
                     "First padding band, as a fraction of the theta period (grows until sound)")
          ->capture_default_str(),
      ebcs::NumberRange::between(1e-3, 2.0));
  ebcs::number_option(
      app.add_option("--frame-margin", o.complex.frame_margin_fraction,
                     "Frame distance outside the pose box, as a fraction of its larger side")
          ->capture_default_str(),
      ebcs::NumberRange::between(1e-3, 10.0));
  return ebcs::run_cli(app, common, argc, argv, [&] {
    // A folder or an unwritable place: exit 2 now, not after the work.
    ebcs::check_output_file("--output", out);
    o.quiet = common.quiet;
    // Progress: a line as each step starts and ends (the triangulation is one CGAL call).
    ebcs::ProgressStep reading(common.quiet, "reading " + in, "reading");
    ebcs::SampleSet s = ebcs::read_samples(in);
    reading.done();
    ebcs::ProgressStep building(
        common.quiet, "triangulating " + std::to_string(s.size()) + " samples", "triangulation");
    ebcs::ComplexFile c = ebcs::run_triangulate_stage(s, o);
    building.done();
    ebcs::ProgressStep writing(common.quiet, "writing " + out, "writing");
    ebcs::write_complex(out, c);
    writing.done();
    if (!common.quiet)
      std::cerr << "ebcs-triangulate: " << c.complex.num_vertices() << " vertices, "
                << c.complex.num_tetrahedra() << " tetrahedra (Euler characteristic "
                << c.euler_whole << ") -> " << out << "\n";
  });
}
