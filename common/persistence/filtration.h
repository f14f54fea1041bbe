#pragma once
// The filtration of one direction: every simplex's value and the simplexwise order.
//
// f(sigma) = +inf for sigma in A, else min over its vertices of P, P(x, y) = F d.(x, y).
// Simplices enter in *decreasing* f, faces before cofaces on ties (lower dimension first),
// then by their canonical index within the dimension: a total order that depends on nothing
// but the complex and the direction.
#include <array>
#include <cstddef>  // complex.h uses size_t without including it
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

// The gradient (F cos a, F sin a) of P, a = angle_deg in radians: P(x, y) = g[0] x + g[1] y.
// Exact multiples of 90 degrees give exact components (cos 90 = 0, not 6e-17), so gravity
// along an axis ties every vertex of a grid row exactly.
std::array<double, 2> potential_gradient(double angle_deg, double force);

// The filtration of `complex` for direction angle_deg and force F: value[dim] for dims 0..3
// and `order` (decreasing value; ties: lower dim first, then lower index) in O(V log V + N) (a
// counting sort over the ranks of the distinct vertex potentials); the result does not depend
// on the number of threads. Throws std::invalid_argument on a non-finite angle or force, a
// non-finite vertex potential, or alpha flags whose sizes do not match the simplex counts.
Filtration make_filtration(const Complex& complex, double angle_deg, double force);

// position[dim][index]: where simplex (dim, index) stands in filtration.order.
using FiltrationPositions = std::array<std::vector<int64_t>, 4>;
FiltrationPositions filtration_positions(const Filtration& filtration);

}  // namespace ebcs
