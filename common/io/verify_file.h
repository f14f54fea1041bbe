#pragma once
// The verify file (format "ebcs-verify", docs/formats.md): what ebcs-verify writes into a run
// folder, per direction and cage the lower bound u-, the upper bound u+ proved by a checked
// escape path, and the path (the record: common/verify/verified_cages.h). The one owner of that
// layout.
#include <cstdint>
#include <string>

#include "common/verify/verified_cages.h"

namespace ebcs {

constexpr const char* kVerifyFormat = "ebcs-verify";
constexpr int64_t kVerifyFormatVersion = 1;

void write_verify(const std::string& path, const VerifyFile& v);
VerifyFile read_verify(const std::string& path);

}  // namespace ebcs
