#pragma once
// A Pose as a record field (common/util/field_table.h): stored as one N x 3 dataset (x, y,
// theta in radians), reported as three columns x, y and theta_deg (cages.csv and summary.json
// give angles in degrees), printed as x and y with 5 significant digits (a part in metres
// prints as well as one in millimetres) and theta with 3 decimals.
#include <vector>

#include "common/geometry/shape.h"
#include "common/util/field_table.h"
#include "common/util/json_number.h"

namespace ebcs {

template <>
struct ColumnTraits<Pose> {
  using Stored = double;
  static constexpr size_t width = 3;
  static void append(std::vector<double>& column, const Pose& p) {
    column.insert(column.end(), {p.x, p.y, p.theta});
  }
  static Pose at(const std::vector<double>& column, size_t row) {
    return {column[3 * row], column[3 * row + 1], column[3 * row + 2]};
  }
  template <class Sink>
  static void report(Sink& sink, const char*, const TableColumn&, const Pose& p) {
    sink("x", TableColumn{"x", 10, 5, 'g'}, p.x);
    sink("y", TableColumn{"y", 10, 5, 'g'}, p.y);
    sink("theta_deg", TableColumn{"theta_deg", 10, 3, 'f'}, degrees(p.theta));
  }
};

}  // namespace ebcs
