#pragma once
// The conventions every executable shares: --help, --version, --threads, --quiet,
// --config FILE (CLI11's TOML config: every option can live in a file under configs/), and
// the documented exit codes (0 ok, 2 usage, 3 bad input, 1 other failure).
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>

namespace ebcs {

struct CommonOptions {
  int threads = 0;  // 0 = all hardware threads
  bool quiet = false;
};

// Adds the shared flags to `app`. Call before declaring the tool's own options.
void add_common_options(CLI::App& app, CommonOptions& common);

// Relaunches the process once with huge pages for the heap where that helps
// (common/util/huge_pages.h), then parses argv, sets up the TBB thread limit for the duration of `body`, runs it and maps
// exceptions to exit codes: CLI11 errors -> 2 (or 0 for --help/--version), InputError -> 3
// (message on stderr, prefixed with the tool's name), anything else -> 1.
int run_cli(CLI::App& app, const CommonOptions& common, int argc, char** argv,
            const std::function<void()>& body);

}  // namespace ebcs
