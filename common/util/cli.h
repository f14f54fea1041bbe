#pragma once
// The conventions every executable shares: --help, --version, --threads, --quiet,
// --config FILE (CLI11's TOML config: every option can live in a file under configs/; paths
// in it are relative to it, see path_option), and the documented exit codes (0 ok, 2 usage,
// 3 bad input, 1 other failure).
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

// Paths in a --config file are relative to that file's folder, so a config names its inputs
// the same way from any current folder (configs/default-example.toml says
// part = "../examples/obj1.wkt"). Values given on the command line, and absolute paths, are
// taken as written (relative to the current folder). Mark every path-valued option, inputs
// and outputs alike, of `app` or of its subcommands; `app` is the one given to
// add_common_options. Returns `option`.
CLI::Option* path_option(CLI::App& app, CLI::Option* option);

// The rule: what `value`, written in the config file `config_file`, names. Empty and absolute
// values are returned unchanged; a relative one is joined to the config file's folder (made
// absolute with its symbolic links resolved, so a value's ".." means what the file system
// means) and normalised.
std::string resolve_config_path(const std::string& value, const std::string& config_file);

// Relaunches the process once with huge pages for the heap where that helps
// (common/util/huge_pages.h), then parses argv, sets up the TBB thread limit for the duration of `body`, runs it and maps
// exceptions to exit codes: CLI11 errors -> 2 (or 0 for --help/--version), InputError -> 3
// (message on stderr, prefixed with the tool's name), anything else -> 1.
int run_cli(CLI::App& app, const CommonOptions& common, int argc, char** argv,
            const std::function<void()>& body);

}  // namespace ebcs
