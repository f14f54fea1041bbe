#pragma once
// What every stage file shares (docs/formats.md): written atomically, root attributes format
// and format_version, the stage's own datasets, then groups provenance and timings and the
// `complete` marker; and the readers' check that a set of columns all have the same rows.
// Used by every common/io/*_file.cpp.
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "common/io/hdf5_file.h"

namespace ebcs {

// Writes `path` through an AtomicOutput: creates the file, sets format/format_version, calls
// `body` for the stage's datasets and attributes, writes provenance (tool, threads,
// provenance_parameters) and timings, marks it complete, closes it and commits the rename.
// Nothing is published if `body` (or any step) throws.
void write_stage_file(const std::string& path, const char* format, int64_t version,
                      const std::string& tool, int64_t threads,
                      const std::map<std::string, std::string>& provenance_parameters,
                      const std::map<std::string, double>& timings,
                      const std::function<void(h5::File&)>& body);

// Throws InputError("<path>: dataset '<what>' has <got> rows, expected <want>") unless
// got == want.
void require_rows(const std::string& path, const std::string& what, size_t got, size_t want);

// Checks a set of datasets against one row count: RowCheck rows(path, "cages/", n);
// rows("pose", pose.size() / 3); rows("potential", pot.size()); ... (names are prefixed).
class RowCheck {
 public:
  RowCheck(std::string path, std::string prefix, size_t want)
      : path_(std::move(path)), prefix_(std::move(prefix)), want_(want) {}
  const RowCheck& operator()(const std::string& name, size_t got) const {
    require_rows(path_, prefix_ + name, got, want_);
    return *this;
  }

 private:
  std::string path_, prefix_;
  size_t want_;
};

}  // namespace ebcs
