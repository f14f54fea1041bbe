#pragma once
// The filtration of one direction: every simplex's value and the simplexwise order.
//
// f(sigma) = +inf for sigma in A, else min over its vertices of P, P(x, y) = F d.(x, y).
// Simplices enter in *decreasing* f, faces before cofaces on ties (lower dimension first),
// then by their canonical index within the dimension: a total order that depends on nothing
// but the complex and the direction.
#include <cstdint>
#include <vector>

#include "common/complex/complex.h"

namespace ebcs {

// A simplex of any dimension as one integer: dim in the top bits, index below.
struct SimplexId {
  static constexpr int kShift = 40;
  static int64_t make(int dim, int64_t index) { return (int64_t(dim) << kShift) | index; }
  static int dim(int64_t id) { return int(id >> kShift); }
  static int64_t index(int64_t id) { return id & ((int64_t(1) << kShift) - 1); }
};

struct Filtration {
  double angle_deg = 90;  // direction d at angle alpha from +x, counter-clockwise
  double force = 1;       // F
  // value[dim][index]
  std::vector<double> value[4];
  // All simplices of all dimensions in filtration order (decreasing value), as SimplexId.
  std::vector<int64_t> order;
};

}  // namespace ebcs
