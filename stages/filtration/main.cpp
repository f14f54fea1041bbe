// ebcs-filtration: simplex values and the filtration order for one or more directions.
#include <iostream>

#include "common/io/output_folder.h"
#include "common/util/cli.h"
#include "common/util/progress.h"
#include "stages/filtration/filtration_stage.h"

int main(int argc, char** argv) {
  CLI::App app{"Order the simplices of a complex by decreasing potential", "ebcs-filtration"};
  ebcs::CommonOptions common;
  ebcs::add_common_options(app, common);
  ebcs::FiltrationStageOptions o;
  std::string in, out;
  ebcs::path_option(app, app.add_option("complex", in, "Complex file from ebcs-triangulate"))
      ->required();
  ebcs::number_option(
      app.add_option("--direction,-d", o.angles_deg,
                     "Uphill direction(s) of the potential, degrees from +x (90: gravity down); "
                     "repeat or comma-separate for several")
          ->delimiter(',')
          ->capture_default_str(),
      ebcs::NumberRange::any());
  ebcs::number_option(app.add_option("--force-bound,-F", o.force, "Force bound F of P = F d.(x, y)")
                          ->capture_default_str(),
                      ebcs::NumberRange::above(0));
  ebcs::number_option(app.add_option("--carve-cages", o.carve_cages,
                                     "Cages per direction whose escape passages get certified "
                                     "balls of their own and certified walls (escape carving; "
                                     "0: none)")
                          ->capture_default_str(),
                      ebcs::NumberRange::between(0, 1000).integer());
  ebcs::path_option(app, app.add_option("-o,--output", out, "Output filtration file (.h5)"))
      ->required();
  return ebcs::run_cli(app, common, argc, argv, [&] {
    // A folder or an unwritable place: exit 2 now, not after the work.
    ebcs::check_output_file("--output", out);
    o.quiet = common.quiet;  // a progress line per direction
    ebcs::ProgressStep reading(common.quiet, "reading " + in, "reading");
    ebcs::ComplexFile c = ebcs::read_complex(in);
    reading.done();
    ebcs::FiltrationFile f = ebcs::run_filtration_stage(c, o);
    ebcs::ProgressStep writing(common.quiet, "writing " + out, "writing");
    ebcs::write_filtration(out, f);
    writing.done();
    if (!common.quiet)
      std::cerr << "ebcs-filtration: " << f.directions.size() << " direction(s) -> " << out << "\n";
  });
}
