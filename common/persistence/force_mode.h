#pragma once
// The force field a run ranks cages in (paper sec. III): gravity (one direction, the part
// falls) or quasi-static pushing (several directions, with the reachability of each cage from
// far ahead). Parsed once, where a name comes in (the --mode flag, a config file, a --cells
// cell, a Python keyword); inside, only the enum is compared. The names are what summary.json,
// the stage file parameters and the cells' cages file names record.
#include <cstdint>
#include <string>
#include <vector>

#include "common/util/errors.h"

namespace ebcs {

enum class ForceMode : uint8_t { kGravity = 0, kPush = 1 };
constexpr int kForceModes = 2;

inline const char* force_mode_name(ForceMode m) {
  return m == ForceMode::kPush ? "push" : "gravity";
}

inline std::vector<std::string> force_mode_names() { return {"gravity", "push"}; }

// "gravity" or "push"; anything else is a UsageError naming `option`.
inline ForceMode parse_force_mode(const std::string& name, const char* option = "--mode") {
  if (name == "gravity") return ForceMode::kGravity;
  if (name == "push") return ForceMode::kPush;
  throw UsageError(std::string(option) + " must be gravity or push, got '" + name + "'");
}

}  // namespace ebcs
