#pragma once
// The documented exit codes, the errors that map to them, and the rule for messages about a
// number out of range (shared by the command-line checks in common/util/cli.h and the checks
// of library callers, e.g. ebcs::validate_options).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace ebcs {

// Documented exit codes of every executable (docs/formats.md). kExitBrokenBound: ebcs-verify
// (and ebcs-synthesize --verify) found some u+ < u-, a broken lower bound.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,
  kExitUsage = 2,
  kExitBadInput = 3,
  kExitBrokenBound = 4
};

// Bad user input (a file that cannot be read, parsed or validated). The message names the
// file and the problem; executables map it to exit code 3.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A command line (or config file) that does not make sense: options that do not fit together
// or a value out of range. Thrown before any work starts; executables map it to exit code 2.
// The message names the option(s), e.g. "--angles is for --mode push; ...".
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A number as a message shows it: %g (so 1e+308, never 309 digits).
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The values a numeric option accepts, written as a person would: "in (0, 1]", ">= 0",
// "an integer >= 1", "a finite number". NaN and infinities are never in a range.
class NumberRange {
 public:
  static NumberRange any() { return NumberRange(); }  // any finite number
  static NumberRange at_least(double lo) { return NumberRange(lo, kNone, true, false); }
  static NumberRange above(double lo) { return NumberRange(lo, kNone, false, false); }
  // [lo, hi] by default; lo_closed/hi_closed = false make that end open.
  static NumberRange between(double lo, double hi, bool lo_closed = true, bool hi_closed = true) {
    return NumberRange(lo, hi, lo_closed, hi_closed);
  }
  NumberRange integer() const {
    NumberRange r = *this;
    r.integer_ = true;
    return r;
  }

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (integer_ && v != std::floor(v)) return false;
    if (lo_closed_ ? v < lo_ : v <= lo_) return false;
    if (hi_closed_ ? v > hi_ : v >= hi_) return false;
    return true;
  }

  std::string describe() const {
    const bool has_lo = std::isfinite(lo_), has_hi = std::isfinite(hi_);
    std::string s;
    if (has_lo && has_hi)
      s = std::string("in ") + (lo_closed_ ? "[" : "(") + format_number(lo_) + ", " +
          format_number(hi_) + (hi_closed_ ? "]" : ")");
    else if (has_lo)
      s = (lo_closed_ ? ">= " : "> ") + format_number(lo_);
    else if (has_hi)
      s = (hi_closed_ ? "<= " : "< ") + format_number(hi_);
    if (integer_) return s.empty() ? "an integer" : "an integer " + s;
    return s.empty() ? "a finite number" : s;
  }

 private:
  static constexpr double kNone = std::numeric_limits<double>::infinity();  // no bound
  NumberRange() = default;
  NumberRange(double lo, double hi, bool lo_closed, bool hi_closed)
      : lo_(lo), hi_(hi), lo_closed_(lo_closed), hi_closed_(hi_closed) {}
  double lo_ = -kNone, hi_ = kNone;
  bool lo_closed_ = false, hi_closed_ = false, integer_ = false;
};

// "--nu must be in (0, 1], got 1.5": `value` is the text as given, shown with %g if it is a
// number and quoted if not.
inline std::string range_message(const std::string& option, const NumberRange& range,
                                 const std::string& value) {
  const size_t b = value.find_first_not_of(" \t"), e = value.find_last_not_of(" \t");
  const std::string t = b == std::string::npos ? "" : value.substr(b, e - b + 1);
  char* end = nullptr;
  const double v = t.empty() ? 0 : std::strtod(t.c_str(), &end);
  const bool number = !t.empty() && end && *end == '\0';
  return option + " must be " + range.describe() + ", got " +
         (number ? format_number(v) : "'" + value + "'");
}

// Throws UsageError(range_message(...)) unless `value` is in `range`: for checks after
// parsing (library callers, values that depend on other options).
inline void check_number(const std::string& option, double value, const NumberRange& range) {
  if (!range.contains(value)) throw UsageError(range_message(option, range, format_number(value)));
}

}  // namespace ebcs
