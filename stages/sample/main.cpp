// ebcs-sample: draw colliding poses with sound ball radii (docs/design.md, "Sampling and the ball
// radius").
#include <iostream>

#include "common/io/output_folder.h"
#include "common/util/cli.h"
#include "common/util/errors.h"
#include "common/util/progress.h"
#include "common/util/resources.h"
#include "common/io/samples_file.h"
#include "stages/sample/sample_stage.h"
#include "stages/sample/sampling_options.h"

int main(int argc, char** argv) {
  CLI::App app{"Sample colliding part poses with penetration-depth ball radii", "ebcs-sample"};
  ebcs::CommonOptions common;
  ebcs::add_common_options(app, common);
  ebcs::SampleStageOptions o;
  std::string out;
  std::vector<double> center;
  ebcs::path_option(app, app.add_option("--part,-p", o.part_file,
                                        "Part: WKT polygon/multipolygon or OBJ/OFF/STL mesh"))
      ->required();
  ebcs::path_option(
      app, app.add_option("--gripper,-g", o.gripper_file, "Gripper: WKT polygon/multipolygon"))
      ->required();
  using ebcs::NumberRange;
  ebcs::add_sampling_options(app, ebcs::sampling_flags(o, center));
  ebcs::number_option(app.add_option("--max-attempts", o.max_attempts,
                                     "Stop after this many attempts (0: no limit)"),
                      NumberRange::at_least(0).integer());
  ebcs::path_option(app, app.add_option("-o,--output", out, "Output samples file (.h5)"))
      ->required();
  bool force = false;
  app.add_flag("--force", force,
               "Run even if the memory estimate for --samples exceeds the available memory");
  return ebcs::run_cli(app, common, argc, argv, [&] {
    // A folder or an unwritable place: exit 2 now, not after the work.
    ebcs::check_output_file("--output", out);
    o.quiet = common.quiet;
    // Told in advance, before any file is read or written (common/util/resources.h).
    ebcs::check_memory(ebcs::sample_stage_peak_bytes(o.samples), "--samples", o.samples, force,
                       common.quiet);
    if (center.size() == 2) o.rotation_center = ebcs::Vec2{center[0], center[1]};
    ebcs::SampleSet s = ebcs::run_sample_stage(o);
    ebcs::write_samples(out, s);
    if (int64_t(s.size()) < o.samples)
      ebcs::warn(common.quiet, "kept " + std::to_string(s.size()) + " of the " +
                                   std::to_string(o.samples) +
                                   " samples asked for: the attempt limit (--max-attempts " +
                                   std::to_string(o.max_attempts) + ") was reached");
    if (!common.quiet)
      std::cerr << "ebcs-sample: " << s.size() << " samples from " << s.attempts
                << " attempts (acceptance " << s.acceptance_rate << ") -> " << out << "\n";
  });
}
