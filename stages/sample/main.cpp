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
  ebcs::number_option(app.add_option("--samples,-n", o.samples, "Kept (colliding) samples to draw")
                          ->capture_default_str(),
                      NumberRange::at_least(1).integer());
  ebcs::number_option(app.add_option("--seed", o.seed, "Random seed")->capture_default_str(),
                      NumberRange::at_least(0).integer());
  ebcs::number_option(
      app.add_option("--nu", o.nu, "Shrink factor nu of the ball radius")->capture_default_str(),
      NumberRange::between(0, 1, false, true));
  ebcs::number_option(
      app.add_option("--eps", o.eps,
                     "Depth tolerance eps subtracted before shrinking, absolute (default: "
                     "relative to the scene, 1e-6 rho + 1e-12 times the largest pose-box "
                     "coordinate)"),
      NumberRange::at_least(0));
  ebcs::number_option(
      app.add_option("--theta-scale-factor", o.theta_scale_factor,
                     "Lifted z = s*theta with s = factor*rho (0: auto, see common/lift/lift.h)")
          ->capture_default_str(),
      NumberRange::at_least(0));
  ebcs::number_option(app.add_option("--theta-scale", o.theta_scale,
                                     "Absolute theta scale s (overrides the factor)"),
                      NumberRange::at_least(0));
  app.add_option("--depth-backend", o.depth_backend, "Penetration depth: exact or libccd")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "libccd"}));
  app.add_option("--radius-bound", o.radius_bound,
                 "Ball radius bound: support (per-piece rotation bound, tighter) or rho "
                 "(depth / sqrt(1 + rho^2/s^2))")
      ->capture_default_str()
      ->check(CLI::IsMember({"support", "rho"}));
  ebcs::number_option(app.add_option("--rotation-center", center,
                                     "Part rotation centre x,y (default: area centroid)")
                          ->expected(2)
                          ->delimiter(','),
                      NumberRange::any());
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
    ebcs::check_memory(ebcs::sample_stage_peak_bytes(o.samples), o.samples, force, common.quiet);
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
