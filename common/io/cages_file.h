#pragma once
// The cages file (format "ebcs-cages", docs/formats.md): per direction, the H2 persistence
// diagram with each pair's fate, and the ranked cages. The one owner of that layout.
#include <map>
#include <string>
#include <vector>

#include "common/cages/cages.h"

namespace ebcs {

constexpr const char* kCagesFormat = "ebcs-cages";
// 2: the diagram keeps zero-persistence pairs as a count (diagram attr zero_persistence_pairs),
// status 6 same-escape, cages/escape_event.
constexpr int64_t kCagesFormatVersion = 3;

struct CagesFile {
  std::vector<DirectionCages> directions;
  std::string filtration_content_sha256;
  std::map<std::string, std::string> parameters;  // engine, min_energy, mode
  int64_t threads = 0;
  std::string ebcs_version;  // the ebcs that wrote the file (provenance)
  std::map<std::string, double> timings;
};

// Identity of a cages result: its filtration and its parameters.
std::string cages_content_sha256(const CagesFile& c);

void write_cages(const std::string& path, const CagesFile& c);
CagesFile read_cages(const std::string& path);

}  // namespace ebcs
