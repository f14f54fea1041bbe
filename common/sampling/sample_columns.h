#pragma once
// A SampleSet's per-sample columns, declared once (the rules of common/util/field_table.h):
// the samples file writes and reads them (common/io/samples_file.cpp), its content hash covers
// the hashed ones, and the Python reader returns them (pipelines/python/readers.cpp), all by
// walking this table. The samples are columns, not records (one vector per field: up to 10^7
// rows), so the table lists vectors of the set; the poses are three of them stored as one
// N x 3 dataset. Cross-column rules (attempts increasing and below the attempts made, rounds
// in order) stay with the reader.
#include <cstdint>
#include <tuple>
#include <vector>

#include "common/sampling/sample_set.h"
#include "common/util/field_table.h"

namespace ebcs {

template <class T>
struct SampleColumn {
  const char* name;
  std::vector<T> SampleSet::*member;
  FieldRule rule;
  bool hashed;           // part of the content hash (the samples' geometry)
  bool zero_when_empty;  // an empty vector means all 0, and a file without it too (older files)
};

// x, y and theta (radians, [0, 2 pi)) as one N x 3 dataset.
struct SamplePoseColumns {
  const char* name;
  std::vector<double> SampleSet::*x;
  std::vector<double> SampleSet::*y;
  std::vector<double> SampleSet::*theta;
};

inline const auto& sample_columns() {
  using R = FieldRule;
  static const auto table = std::make_tuple(
      SamplePoseColumns{"poses", &SampleSet::x, &SampleSet::y, &SampleSet::theta},
      SampleColumn<double>{"depth", &SampleSet::depth, R::kNonNegative, true, false},
      SampleColumn<double>{"radius", &SampleSet::radius, R::kNonNegative, true, false},
      SampleColumn<int64_t>{"attempt", &SampleSet::attempt, R::kAny, false, false},
      SampleColumn<int32_t>{"round", &SampleSet::round, R::kAny, false, true});
  return table;
}

}  // namespace ebcs
