#include "common/persistence/triangle_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ebcs {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// A corner of a sub-triangle: its dyadic barycentric coordinates (along v1 - v0, v2 - v0),
// its interpolated potential, and which balls hold it (bit k: ball of vertex k).
struct Corner {
  double l1, l2, potential;
  unsigned balls;
};

struct Piece {
  double bound;  // lowest corner potential
  int depth;
  Corner c[3];
};

struct HigherBound {
  bool operator()(const Piece& a, const Piece& b) const { return a.bound > b.bound; }
};

}  // namespace

double covered_triangle_bound(const std::array<double, 3>* v, const double* pot,
                              const double* rad, double gradient_norm, double stop_at,
                              const TriangleCoverBudget& budget) {
  double mag = 0, pmag = 0, pmax = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) mag = std::max(mag, std::fabs(v[k][size_t(c)]));
    pmag = std::max(pmag, std::fabs(pot[k]));
    pmax = std::max(pmax, pot[k]);
  }
  // Relative terms only, so that a scene scaled by k gets k times the bound.
  const double margin = (32 * kEps + 1e-12) * pmag + 4 * kEps * gradient_norm * mag;
  const double lowest = std::min({pot[0], pot[1], pot[2]});
  // The radius a computed corner must be within, per ball (negative: the ball holds nothing).
  const double position_error = 64 * kEps * mag;
  double inner2[3];
  for (int k = 0; k < 3; ++k) {
    const double r = rad[k] * (1 - 1e-12) - position_error;
    inner2[k] = r > 0 && std::isfinite(r) ? r * r : -1;
  }
  if (inner2[0] < 0 && inner2[1] < 0 && inner2[2] < 0) return lowest - margin;

  double e1[3], e2[3];
  for (int c = 0; c < 3; ++c) {
    e1[c] = v[1][size_t(c)] - v[0][size_t(c)];
    e2[c] = v[2][size_t(c)] - v[0][size_t(c)];
  }
  const double dp1 = pot[1] - pot[0], dp2 = pot[2] - pot[0];
  auto corner = [&](double l1, double l2) {
    Corner q{l1, l2, pot[0] + l1 * dp1 + l2 * dp2, 0};
    double p[3];
    for (int c = 0; c < 3; ++c) p[c] = v[0][size_t(c)] + l1 * e1[c] + l2 * e2[c];
    for (int k = 0; k < 3; ++k) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double d = p[c] - v[k][size_t(c)];
        d2 += d * d;
      }
      if (d2 <= inner2[k]) q.balls |= 1u << k;
    }
    return q;
  };
  auto piece = [](const Corner& a, const Corner& b, const Corner& c, int depth) {
    return Piece{std::min({a.potential, b.potential, c.potential}), depth, {a, b, c}};
  };
  auto midpoint = [&](const Corner& a, const Corner& b) {
    return corner(0.5 * (a.l1 + b.l1), 0.5 * (a.l2 + b.l2));  // dyadic: exact
  };

  thread_local std::vector<Piece> heap;
  heap.clear();
  const HigherBound higher;
  heap.push_back(piece(corner(0, 0), corner(1, 0), corner(0, 1), 0));
  size_t splits = 0;
  double bound = pmax;  // every piece dropped: no free pose in the triangle
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), higher);
    const Piece f = heap.back();
    heap.pop_back();
    if (f.c[0].balls & f.c[1].balls & f.c[2].balls) continue;  // inside one ball
    // Every piece left is at least as high as f: f's bound holds for the whole triangle.
    if (f.bound >= stop_at || f.depth >= budget.max_depth || splits >= budget.max_splits) {
      bound = f.bound;
      break;
    }
    ++splits;
    const Corner m01 = midpoint(f.c[0], f.c[1]), m12 = midpoint(f.c[1], f.c[2]),
                 m20 = midpoint(f.c[2], f.c[0]);
    const Piece children[4] = {piece(f.c[0], m01, m20, f.depth + 1),
                               piece(m01, f.c[1], m12, f.depth + 1),
                               piece(m20, m12, f.c[2], f.depth + 1),
                               piece(m01, m12, m20, f.depth + 1)};
    for (const Piece& c : children) {
      heap.push_back(c);
      std::push_heap(heap.begin(), heap.end(), higher);
    }
  }
  return std::min(bound, pmax) - margin;
}

}  // namespace ebcs
