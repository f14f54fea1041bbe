#pragma once
// A verified cage's fields, declared once (common/util/field_table.h): the verify file's cage
// datasets (common/io/verify_file.cpp), verify.json's cage entries (pipelines/verify/verify.cpp)
// and the Python records (pipelines/python/records.cpp) walk this table. The escape path is
// not a column (its poses vary in number): the verify file stores it beside, as offsets.
#include <tuple>

#include "common/geometry/pose_columns.h"
#include "common/util/field_table.h"
#include "common/verify/verified_cages.h"

namespace ebcs {

inline const auto& verified_cage_fields() {
  using R = FieldRule;
  static const auto table = std::make_tuple(
      field("cage_index", &VerifiedCage::cage_index, R::kIndex),
      field("pose", &VerifiedCage::pose, R::kPose, true),
      field("potential", &VerifiedCage::potential, R::kFinite, true),
      field("escape_energy", &VerifiedCage::escape_energy, R::kEnergy, true),
      field("found", &VerifiedCage::found, R::kFlag),
      // +inf where no path was found (verify.json says "none").
      field("escape_level_upper", &VerifiedCage::escape_level_upper, R::kFiniteOrInf),
      field("escape_energy_upper", &VerifiedCage::escape_energy_upper, R::kFiniteOrInf, true),
      field("planner", &VerifiedCage::planner, R::kAny, true),
      field("seconds", &VerifiedCage::seconds, R::kNonNegative, true),
      field("path_length", &VerifiedCage::path_length, R::kNonNegative, true),
      field("broken", &VerifiedCage::broken, R::kFlag, true));
  return table;
}

}  // namespace ebcs
