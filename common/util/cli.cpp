#include "common/util/cli.h"

#include <tbb/global_control.h>

#include <iostream>
#include <thread>

#include "common/util/errors.h"
#include "common/util/huge_pages.h"

namespace ebcs {

void add_common_options(CLI::App& app, CommonOptions& common) {
  app.set_version_flag("--version", std::string(app.get_name()) + " (ebcs) " + EBCS_VERSION);
  app.set_config("--config", "", "Read options from a TOML file (see configs/)");
  // A misspelt key in a config file is an error, not silently ignored.
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_option("--threads", common.threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet,-q", common.quiet, "No progress output on stderr");
  app.footer("Exit codes: 0 ok, 1 failure, 2 usage error, 3 bad input.");
}

int run_cli(CLI::App& app, const CommonOptions& common, int argc, char** argv,
            const std::function<void()>& body) {
  relaunch_with_huge_pages(argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 reports --help/--version as "errors" with exit code 0.
    int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  try {
    size_t threads = common.threads > 0 ? size_t(common.threads)
                                        : std::max(1u, std::thread::hardware_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    body();
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const CLI::Error& e) {
    std::cerr << app.get_name() << ": usage error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": failure: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace ebcs
