#pragma once
// A cage's fields, declared once (common/util/field_table.h): the cages file's datasets
// (common/io/cages_file.cpp), the cage columns of summary.json and cages.csv and the printed
// table (pipelines/synthesize/summary.cpp), and the Python records (pipelines/python/records.cpp)
// all walk this table. The reported fields come first, in the order cages.csv gives them.
#include <tuple>

#include "common/cages/cages.h"
#include "common/geometry/pose_columns.h"
#include "common/util/field_table.h"

namespace ebcs {

inline const auto& cage_fields() {
  using R = FieldRule;
  static const auto table = std::make_tuple(
      field("pose", &Cage::pose, R::kPose, true),
      field("escape_energy", &Cage::escape_energy, R::kEnergy, true,
            {"escape_energy", 14, 6, 'g'}),
      field("paper_energy", &Cage::paper_energy, R::kFiniteOrInf, true,
            {"paper_energy", 14, 6, 'g'}),
      field("void_tetrahedra", &Cage::void_tetrahedra, R::kIndex, true, {"void_tets", 9, 0, 'd'}),
      field("void_volume", &Cage::void_volume, R::kNonNegative, true),
      field("potential", &Cage::potential, R::kFinite, true),
      field("reachable", &Cage::reachable, R::kFlag, true, {"reachable", 0, 0, 's'}),
      // Not reported: how the cage was found (what a reader of the cages file cross-checks).
      field("escape_level", &Cage::escape_level, R::kFiniteOrInf),
      field("escape_event", &Cage::escape_event, R::kAny),
      field("pair", &Cage::pair, R::kIndex),
      field("tetrahedron", &Cage::tetrahedron, R::kIndex));
  return table;
}

}  // namespace ebcs
