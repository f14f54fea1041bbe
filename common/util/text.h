#pragma once
// Doubles as text for provenance records and reuse checks: 17 significant digits, so the text
// reads back as the same double and equal parameters always compare equal as text.
#include <cstdio>
#include <string>

namespace ebcs {
inline std::string exact_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace ebcs
