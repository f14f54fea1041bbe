#pragma once
// Provenance and timings groups that every stage file carries (docs/formats.md).
// (Declared by the samples/stage authors; implemented in provenance.cpp.)
#include <cstdint>
#include <map>
#include <string>

#include "common/io/hdf5_file.h"

namespace ebcs {

struct Provenance {
  std::string tool;         // e.g. "ebcs-sample"
  std::string version;      // EBCS_VERSION
  int64_t threads = 0;      // worker threads used
  std::string created_utc;  // ISO 8601
  std::string hostname;
  std::map<std::string, std::string> parameters;
};

// Writes group "provenance" under `parent`: attributes tool, version, threads, created_utc,
// hostname, and one string attribute per parameter (in a subgroup "parameters").
void write_provenance(const h5::Group& parent, const std::string& tool, int64_t threads,
                      const std::map<std::string, std::string>& parameters);
Provenance read_provenance(const h5::Group& parent);

// Group "timings": one double attribute per phase, seconds.
void write_timings(const h5::Group& parent, const std::map<std::string, double>& seconds);
std::map<std::string, double> read_timings(const h5::Group& parent);

// The current time in UTC, ISO 8601 to the second ("2024-05-01T12:34:56Z").
std::string utc_now_iso8601();
// This machine's host name ("unknown" if it cannot be had).
std::string host_name();

}  // namespace ebcs
