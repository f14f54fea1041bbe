#pragma once
// The samples file (format "ebcs-samples", see docs/formats.md): what ebcs-sample writes and
// ebcs-triangulate reads (the record: common/sampling/sample_set.h). This header is the one
// owner of that layout.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/sampling/sample_set.h"

namespace ebcs {

constexpr const char* kSamplesFormat = "ebcs-samples";
constexpr int64_t kSamplesFormatVersion = 1;

// A hash of the samples' content (arrays, geometry, parameters), independent of file
// timestamps and thread count: what later stages record as their input's identity.
std::string samples_content_sha256(const SampleSet& samples);
// The sampling parameters as text, for provenance records.
std::map<std::string, std::string> sampling_parameter_text(const SampleSet& samples);

// Writes atomically (temporary file + fsync + rename).
void write_samples(const std::string& path, const SampleSet& samples);
// Throws InputError naming the file for a foreign, older, newer, incomplete or corrupt file.
SampleSet read_samples(const std::string& path);

}  // namespace ebcs
