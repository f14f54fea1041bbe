#pragma once
// What run_cli (common/util/cli.h) says of a command line CLI11 refused: the nearest valid
// option, subcommand or config key, and for a value from a --config file, its file and line.
// Internal to ebcs_cli.
#include <CLI/CLI.hpp>

#include <string>

namespace ebcs {

std::string explain_parse_error(const CLI::App& app, const CLI::ParseError& e, int argc,
                                char** argv);

}  // namespace ebcs
