// ebcs-verify: an upper bound on each cage's escape energy from a checked escape path.
#include <filesystem>
#include <iostream>
#include <memory>

#include "common/io/output_folder.h"
#include "common/util/cli.h"
#include "common/util/progress.h"
#include "pipelines/verify/verify.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Prove upper bounds on the escape energies of a run's cages by checked escape paths "
      "(exit code 4: a path broke a lower bound)",
      "ebcs-verify"};
  ebcs::CommonOptions common;
  ebcs::add_common_options(app, common);
  ebcs::VerifyOptions o;
  ebcs::path_option(app, app.add_option("run_dir", o.run_dir,
                                        "An ebcs-synthesize output folder (summary.json, "
                                        "samples.h5, cages-<k>.h5)"))
      ->required();
  std::string planners;
  for (const std::string& p : ebcs::verify_planner_names())
    planners += (planners.empty() ? "" : ", ") + p;
  app.add_option("--planner", o.planner, "Escape-path planner: " + planners)
      ->capture_default_str()
      ->check(CLI::IsMember(ebcs::verify_planner_names()));
  using ebcs::NumberRange;
  ebcs::number_option(
      app.add_option("--time-limit", o.time_limit, "Seconds per cage")->capture_default_str(),
      NumberRange::above(0));
  ebcs::number_option(
      app.add_option("--cages", o.cages, "Verify the first N cages of each direction (0: all)")
          ->capture_default_str(),
      NumberRange::at_least(0).integer());
  ebcs::number_option(
      app.add_option("--seed", o.seed, "Random seed of the OMPL planners")->capture_default_str(),
      NumberRange::at_least(0).integer());
  std::string lock_mode = "wait";
  app.add_option("--lock", lock_mode,
                 "When a run is writing run_dir: wait for it, or fail naming its pid")
      ->capture_default_str()
      ->check(CLI::IsMember({"wait", "fail"}));
  bool broken = false;
  const int rc = ebcs::run_cli(app, common, argc, argv, [&] {
    o.quiet = common.quiet;
    // The run folder's lock (docs/cli.md): verify reads the summary and stage files and
    // rewrites summary.json and cages.csv, so no ebcs-synthesize may change them meanwhile.
    // A missing folder is left to run_verify, which names it (exit 3).
    std::unique_ptr<ebcs::FolderLock> lock;
    if (std::filesystem::is_directory(o.run_dir))
      lock = std::make_unique<ebcs::FolderLock>(o.run_dir, ebcs::parse_lock_mode(lock_mode),
                                                common.quiet, "ebcs-verify");
    ebcs::VerifyResult r = ebcs::run_verify(o);
    ebcs::merge_verify_into_run(o.run_dir, r);
    std::cout << ebcs::verify_table(r);
    for (const std::string& m : r.broken) std::cerr << "ebcs-verify: " << m << "\n";
    broken = !r.broken.empty();
    ebcs::note(common.quiet, "results in " + o.run_dir + "/verify.json and verify.h5");
  });
  if (rc == 0 && broken) return ebcs::kExitBrokenBound;
  return rc;
}
