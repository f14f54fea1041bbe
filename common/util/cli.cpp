#include "common/util/cli.h"

#include <sys/stat.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/util/cli_config.h"
#include "common/util/cli_messages.h"
#include "common/util/errors.h"
#include "common/util/huge_pages.h"
#include "common/util/input_file.h"
#include "common/util/progress.h"
#include "common/util/resources.h"

namespace ebcs {

namespace {

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

CLI::Option* number_option(CLI::Option* option, const NumberRange& range) {
  option->check(CLI::Validator(
      [range](std::string& value) -> std::string {
        const std::string t = trim(value);
        char* end = nullptr;
        const double v = t.empty() ? 0 : std::strtod(t.c_str(), &end);
        if (!t.empty() && end && *end == '\0' && range.contains(v)) return "";
        // run_cli turns "--nu: must be ..." into "--nu must be ...".
        const std::string m = range_message("", range, value);
        return m.substr(1);
      },
      range.describe(), ""));
  return option;
}

void add_common_options(CLI::App& app, CommonOptions& common) {
  app.set_version_flag("--version", std::string(app.get_name()) + " (ebcs) " + EBCS_VERSION);
  app.config_formatter(std::make_shared<TomlConfig>(app));
  app.set_config("--config", "",
                 "Read options from a TOML file (see configs/); relative paths in it are "
                 "relative to the file's folder");
  // A misspelt key in a config file is an error, not silently ignored.
  app.allow_config_extras(CLI::config_extras_mode::error);
  number_option(app.add_option("--threads", common.threads, "Worker threads (0 = all cores)"),
                NumberRange::at_least(0).integer());
  app.add_flag("--quiet,-q", common.quiet,
               "No progress, notes or warnings on stderr (results still go to stdout; errors "
               "are always reported)");
  app.footer(
      "Exit codes: 0 ok, 1 failure, 2 usage error, 3 bad input, 4 a broken lower bound "
      "(ebcs-verify, ebcs-synthesize --verify).");
}

int run_cli(CLI::App& app, const CommonOptions& common, int argc, char** argv,
            const std::function<void()>& body) {
  relaunch_with_huge_pages(argv);
  try {
    // CLI11 opens the --config file itself; a folder or a FIFO must be refused before that
    // (a FIFO would block the parse). A missing file is left to CLI11's own message.
    const std::string config = config_argument(argc, argv);
    struct stat st {};
    if (!config.empty() && ::stat(config.c_str(), &st) == 0)
      check_input_file(config, "config file");
  } catch (const InputError& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 reports --help/--version as "errors" with exit code 0.
    if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kExitOk : kExitUsage;
    std::cerr << app.get_name() << ": usage error: " << explain_parse_error(app, e, argc, argv)
              << "\nRun with --help for more information.\n";
    return kExitUsage;
  }
  try {
    // Never more workers than the cores this process may use: TBB sets up per-thread state up
    // to the limit, so --threads 100000000 would take gigabytes and gain nothing. The files
    // record the threads actually used (active_value of this limit).
    const size_t cores =
        std::min<size_t>(available_cores(), size_t(tbb::info::default_concurrency()));
    size_t threads = common.threads > 0 ? size_t(common.threads) : cores;
    if (threads > cores) {
      warn(common.quiet, "--threads " + std::to_string(common.threads) + " is more than the " +
                             std::to_string(cores) + " core(s) this process may use; using " +
                             std::to_string(cores));
      threads = cores;
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    body();
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << app.get_name() << ": usage error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const CLI::Error& e) {
    std::cerr << app.get_name() << ": usage error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": failure: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace ebcs
