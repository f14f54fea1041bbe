#pragma once
#include <stdexcept>
#include <string>

namespace ebcs {

// Documented exit codes of every executable.
enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitUsage = 2, kExitBadInput = 3 };

// Bad user input (a file that cannot be read, parsed or validated). The message names the
// file and the problem; executables map it to exit code 3.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A command line (or config file) that does not make sense: options that do not fit together
// or a value out of range. Thrown before any work starts; executables map it to exit code 2.
// The message names the option(s), e.g. "--angles is for --mode push, not gravity".
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ebcs
