// ebcs-persistence: H2 persistence pairs, voids and ranked cages.
#include <iostream>

#include "common/io/output_folder.h"
#include "common/util/cli.h"
#include "common/util/progress.h"
#include "common/persistence/force_mode.h"
#include "stages/persistence/persistence_stage.h"

int main(int argc, char** argv) {
  CLI::App app{"Find the voids of free space and the cages they hold", "ebcs-persistence"};
  ebcs::CommonOptions common;
  ebcs::add_common_options(app, common);
  ebcs::PersistenceStageOptions o;
  std::string complex_in, filtration_in, out, mode = "gravity";
  ebcs::path_option(app,
                    app.add_option("complex", complex_in, "Complex file from ebcs-triangulate"))
      ->required();
  ebcs::path_option(
      app, app.add_option("filtration", filtration_in, "Filtration file from ebcs-filtration"))
      ->required();
  ebcs::path_option(app, app.add_option("-o,--output", out, "Output cages file (.h5)"))->required();
  app.add_option_function<std::string>(
         "--engine", [&o](const std::string& name) { o.engine = ebcs::parse_persistence_engine(name); },
         "H2 engine: union-find (fast) or phat (reference)")
      ->default_str(ebcs::kDefaultPersistenceEngine)
      ->check(CLI::IsMember(ebcs::persistence_engine_names()));
  ebcs::number_option(
      app.add_option("--min-energy", o.min_energy, ebcs::kMinEnergyHelp),
      ebcs::NumberRange::at_least(0));
  app.add_option("--mode", mode, "gravity, or push (check reachability along the direction)")
      ->capture_default_str()
      ->check(CLI::IsMember(ebcs::force_mode_names()));
  return ebcs::run_cli(app, common, argc, argv, [&] {
    // A folder or an unwritable place: exit 2 now, not after the work.
    ebcs::check_output_file("--output", out);
    o.push = ebcs::parse_force_mode(mode) == ebcs::ForceMode::kPush;
    o.quiet = common.quiet;  // a progress line per direction
    ebcs::ProgressStep reading(common.quiet, "reading " + complex_in, "reading");
    ebcs::ComplexFile c = ebcs::read_complex(complex_in);
    reading.done();
    ebcs::CagesFile cages = ebcs::run_persistence_stage(c, filtration_in, o);
    ebcs::write_cages(out, cages);
    if (!common.quiet)
      for (const auto& d : cages.directions)
        std::cerr << "ebcs-persistence: direction " << d.angle_deg << " deg: " << d.cages.size()
                  << " cage(s)" << (d.cages.empty() ? "" : ", best escape energy ")
                  << (d.cages.empty() ? 0.0 : d.cages[0].escape_energy) << "\n";
  });
}
