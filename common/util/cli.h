#pragma once
// The conventions every executable shares: --help, --version, --threads, --quiet,
// --config FILE (a TOML file, read with toml++ in cli_config.cpp: every option can live in a
// file under configs/; paths in it are relative to it, see path_option), and the documented
// exit codes (0 ok, 1 other failure, 2 usage, 3 bad input, 4 a broken lower bound).
#include <CLI/CLI.hpp>

#include "common/util/errors.h"  // NumberRange, UsageError

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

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

// Checks every value of `option` (each element of a list) against `range` while parsing, so
// that a bad value is refused (exit 2, range_message) before any work starts. Returns `option`.
CLI::Option* number_option(CLI::Option* option, const NumberRange& range);

// Edit distance (insertions, deletions, substitutions and swaps of adjacent characters).
size_t edit_distance(const std::string& a, const std::string& b);
// The choice nearest to `word` if it is near enough to be a likely typo, else "".
std::string nearest(const std::string& word, const std::vector<std::string>& choices);

// Relaunches the process once with huge pages for the heap where that helps
// (common/util/huge_pages.h), then parses argv, sets up the TBB thread limit for the duration of
// `body`, runs it and maps exceptions to exit codes: CLI11 errors and UsageError -> 2 (or 0 for
// --help/--version), InputError -> 3 (message on stderr, prefixed with the tool's name), anything
// else -> 1. Usage errors are explained: an unknown option or subcommand names the nearest valid
// one
// ("unknown option --sampels (did you mean --samples?)"); a bad key or value in a --config
// file names the file, the line and the key, and the nearest valid key.
int run_cli(CLI::App& app, const CommonOptions& common, int argc, char** argv,
            const std::function<void()>& body);

}  // namespace ebcs
