#pragma once
// Numbers as summary.json, verify.json and cages.csv show them (docs/formats.md): %.10g, the
// infinities as the text "inf" / "-inf", NaN as null, whole numbers without ".0". One owner,
// so that every file a tool writes prints the same number the same way.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace ebcs {

using Json = nlohmann::ordered_json;  // keeps the keys in the order written

inline std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

inline Json json_number(double v) {
  if (std::isinf(v)) return number_text(v);
  if (std::isnan(v)) return nullptr;
  const double r = std::strtod(number_text(v).c_str(), nullptr);     // printed in its %.10g digits
  if (r == std::floor(r) && std::fabs(r) < 1e15) return int64_t(r);  // 1, not 1.0, as always
  return r;
}

inline double degrees(double radians) { return radians * 180.0 / M_PI; }

}  // namespace ebcs
