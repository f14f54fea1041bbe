#include "common/persistence/cover_bounds.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace ebcs {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The point-in-ball test both bounds share (see the header's "Rounding"): per ball, the
// squared radius a computed point must be within (negative: the ball holds nothing).
struct InnerBalls {
  double inner2[CoverBalls::kMax];
  bool any = false;
  InnerBalls(const CoverBalls& balls, double mag) {
    const double position_error = 64 * kEps * mag;
    for (int k = 0; k < balls.count; ++k) {
      const double r = balls.radius[k] * (1 - 1e-12) - position_error;
      inner2[k] = r > 0 && std::isfinite(r) ? r * r : -1;
      any = any || inner2[k] >= 0;
    }
  }
  bool holds(const CoverBalls& balls, int k, const double* p) const {
    if (inner2[k] < 0) return false;
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = p[c] - balls.centre[k][size_t(c)];
      d2 += d * d;
    }
    return d2 <= inner2[k];
  }
};

// The largest coordinate magnitude of the simplex's vertices and of the balls' centres.
double magnitude(const std::array<double, 3>* v, int n, const CoverBalls& balls) {
  double mag = 0;
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) mag = std::max(mag, std::fabs(v[k][size_t(c)]));
  for (int k = 0; k < balls.count; ++k)
    for (int c = 0; c < 3; ++c) mag = std::max(mag, std::fabs(balls.centre[k][size_t(c)]));
  return mag;
}

// Relative terms only, so that a scene scaled by k gets k times the bound.
double potential_margin(const double* pot, int n, double gradient_norm, double mag) {
  double pmag = 0;
  for (int k = 0; k < n; ++k) pmag = std::max(pmag, std::fabs(pot[k]));
  return (32 * kEps + 1e-12) * pmag + 4 * kEps * gradient_norm * mag;
}

// A corner of a sub-triangle: its dyadic barycentric coordinates (along v1 - v0, v2 - v0),
// its interpolated potential, and which balls hold it (bit k: ball k).
struct Corner {
  double l1, l2, potential;
  uint64_t balls;
  int32_t cert;  // the certifier's handle (-1: not evaluated)
};

// A sub-triangle: its corners (indices into the corner pool) and lowest corner potential.
struct Piece {
  double bound;
  int32_t c[3];
  int32_t depth;
};

struct HigherBound {
  bool operator()(const Piece& a, const Piece& b) const { return a.bound > b.bound; }
};

// covered_triangle_bound's check for `known` (see the header): on each edge of the triangle
// (A -> B in barycentric coordinates, from its lower end), the last corner at the depth limit
// whose potential is at most known, and the chain of pieces along the edge that hold the
// segment from it to the next corner: at every depth, the two corners of that piece's edge
// must share no ball. corner(l1, l2) is the search's own corner (the same coordinates give
// the same point, potential and balls, bit for bit: the subdivision's corners are dyadic);
// potential(l1, l2) its potential alone (the same formula), all the bisection needs.
template <class Potential, class MakeCorner>
bool search_cannot_exceed(double known, int max_depth, Potential&& potential, MakeCorner&& corner) {
  const int depth = std::clamp(max_depth, 0, 30);
  const int64_t n = int64_t(1) << depth;
  static constexpr double kEnd[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  for (int e = 0; e < 3; ++e) {
    const double* a = kEnd[e];
    const double* b = kEnd[(e + 1) % 3];
    auto coordinates = [&](int64_t k, bool from_b) {
      const double t = double(from_b ? n - k : k) / double(n);
      return std::pair<double, double>(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
    };
    auto at = [&](int64_t k, bool from_b) {
      const auto [l1, l2] = coordinates(k, from_b);
      return corner(l1, l2);
    };
    auto potential_of = [&](int64_t k, bool from_b) {
      const auto [l1, l2] = coordinates(k, from_b);
      return potential(l1, l2);
    };
    const bool from_b = potential(b[0], b[1]) < potential(a[0], a[1]);
    if (!(potential_of(0, from_b) <= known)) continue;
    // The last k (0 <= k < n) with a potential at most known, by bisection (any such k will
    // do: the argument needs only that one).
    int64_t lo = 0, hi = n;  // at(lo) <= known; at(hi) > known or hi == n
    if (potential_of(n, from_b) <= known) {
      lo = n - 1;
    } else {
      while (hi - lo > 1) {
        const int64_t mid = (lo + hi) / 2;
        (potential_of(mid, from_b) <= known ? lo : hi) = mid;
      }
    }
    bool clean = true;
    for (int d = depth; d >= 0 && clean; --d) {
      const int64_t step = int64_t(1) << (depth - d), first = (lo / step) * step;
      clean = !(at(first, from_b).balls & at(first + step, from_b).balls);
    }
    if (clean) return true;
  }
  return false;
}

}  // namespace

double covered_triangle_bound(const std::array<double, 3>* v, const double* pot,
                              const CoverBalls& balls, double gradient_norm, double stop_at,
                              const TriangleCoverBudget& budget, CoverPoint* argmin,
                              CoverCertifier* certifier, double known) {
  static_assert(CoverBalls::kMax <= 64, "Corner::balls is a 64-bit set");
  if (argmin) argmin->found = false;
  const double mag = magnitude(v, 3, balls);
  const double margin = potential_margin(pot, 3, gradient_norm, mag);
  const double lowest = std::min({pot[0], pot[1], pot[2]});
  const double pmax = std::max({pot[0], pot[1], pot[2]});
  const InnerBalls inner(balls, mag);
  if (!inner.any && !certifier) {
    if (argmin) {
      const int i = pot[0] <= pot[1] && pot[0] <= pot[2] ? 0 : (pot[1] <= pot[2] ? 1 : 2);
      *argmin = {v[i], true};
    }
    return lowest - margin;
  }

  double e1[3], e2[3];
  for (int c = 0; c < 3; ++c) {
    e1[c] = v[1][size_t(c)] - v[0][size_t(c)];
    e2[c] = v[2][size_t(c)] - v[0][size_t(c)];
  }
  const double dp1 = pot[1] - pot[0], dp2 = pot[2] - pot[0];
  // The lifted point at barycentric (l1, l2): one formula for the ball tests, the certifier
  // and the argmin, so a corner is the same point, bit for bit, wherever it is used.
  auto point_at = [&](double l1, double l2) {
    std::array<double, 3> p;
    for (int c = 0; c < 3; ++c) p[size_t(c)] = v[0][size_t(c)] + l1 * e1[c] + l2 * e2[c];
    return p;
  };
  auto potential_at = [&](double l1, double l2) { return pot[0] + l1 * dp1 + l2 * dp2; };
  auto corner = [&](double l1, double l2) {
    Corner q{l1, l2, potential_at(l1, l2), 0, -1};
    const std::array<double, 3> p = point_at(l1, l2);
    for (int k = 0; k < balls.count; ++k)
      if (inner.holds(balls, k, p.data())) q.balls |= uint64_t(1) << k;
    return q;
  };
  if (!argmin && !certifier && known > -std::numeric_limits<double>::infinity() &&
      search_cannot_exceed(known, budget.max_depth, potential_at, corner))
    return lowest - margin;
  thread_local std::vector<Corner> pool;
  thread_local std::vector<Piece> heap;
  pool.clear();
  heap.clear();
  auto add_corner = [&](double l1, double l2) {
    pool.push_back(corner(l1, l2));
    return int32_t(pool.size() - 1);
  };
  auto midpoint = [&](int32_t a, int32_t b) {  // dyadic: exact
    return add_corner(0.5 * (pool[size_t(a)].l1 + pool[size_t(b)].l1),
                      0.5 * (pool[size_t(a)].l2 + pool[size_t(b)].l2));
  };
  const HigherBound higher;
  auto push = [&](int32_t a, int32_t b, int32_t c, int32_t depth) {
    const Corner &x = pool[size_t(a)], &y = pool[size_t(b)], &z = pool[size_t(c)];
    if (x.balls & y.balls & z.balls) return;  // inside one ball: no free pose
    heap.push_back({std::min({x.potential, y.potential, z.potential}), {a, b, c}, depth});
    std::push_heap(heap.begin(), heap.end(), higher);
  };
  // The certifier's test of a piece (its corners evaluated once each, when first needed). A
  // free corner lowers stop_at to its potential: the free part's minimum is no higher.
  const double position_error = 64 * kEps * mag;
  auto certified = [&](const Piece& f) {
    std::array<double, 3> at[3];
    int32_t handle[3];
    bool any_free = false;
    for (int k = 0; k < 3; ++k) {
      Corner& q = pool[size_t(f.c[k])];
      at[k] = point_at(q.l1, q.l2);
      if (q.cert < 0) q.cert = certifier->evaluate(at[k]);
      handle[k] = q.cert;
      if (certifier->free(q.cert)) any_free = true, stop_at = std::min(stop_at, q.potential);
    }
    return !any_free && certifier->certifies(handle, at, 3, position_error);
  };
  push(add_corner(0, 0), add_corner(1, 0), add_corner(0, 1), 0);
  size_t splits = 0;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), higher);
    const Piece f = heap.back();
    heap.pop_back();
    // Wholly in the collision space: no free pose, like a piece inside a ball.
    if (certifier && f.bound < stop_at && certified(f)) continue;
    // Every piece left is at least as high as f: f's bound holds for the whole triangle.
    if (f.bound >= stop_at || f.depth >= budget.max_depth || splits >= budget.max_splits) {
      if (argmin) {
        int pick = -1;
        for (int k = 0; k < 3; ++k) {
          const Corner& q = pool[size_t(f.c[k])];
          if (!q.balls && (pick < 0 || q.potential < pool[size_t(f.c[pick])].potential)) pick = k;
        }
        double l1 = 0, l2 = 0;
        if (pick >= 0) {
          l1 = pool[size_t(f.c[pick])].l1, l2 = pool[size_t(f.c[pick])].l2;
        } else {
          for (int k = 0; k < 3; ++k)
            l1 += pool[size_t(f.c[k])].l1 / 3, l2 += pool[size_t(f.c[k])].l2 / 3;
        }
        argmin->lifted = point_at(l1, l2);
        argmin->found = true;
      }
      return std::min(f.bound, pmax) - margin;
    }
    ++splits;
    const int32_t m01 = midpoint(f.c[0], f.c[1]), m12 = midpoint(f.c[1], f.c[2]),
                  m20 = midpoint(f.c[2], f.c[0]);
    push(f.c[0], m01, m20, f.depth + 1);
    push(m01, f.c[1], m12, f.depth + 1);
    push(m20, m12, f.c[2], f.depth + 1);
    push(m01, m12, m20, f.depth + 1);
  }
  // Every piece dropped: the closed triangle holds no free pose (cover_bounds.h, "Fully
  // covered").
  return kFullyCovered;
}

double covered_edge_bound(const std::array<double, 3>* v, const double* pot,
                          const CoverBalls& balls, double gradient_norm, CoverPoint* argmin,
                          CoverCertifier* certifier) {
  if (argmin) argmin->found = false;
  const double mag = magnitude(v, 2, balls);
  const double margin = potential_margin(pot, 2, gradient_norm, mag);
  const double lowest = std::min(pot[0], pot[1]), highest = std::max(pot[0], pot[1]);
  const InnerBalls inner(balls, mag);
  if (!inner.any && !certifier) {
    if (argmin) *argmin = {v[pot[1] < pot[0] ? 1 : 0], true};
    return lowest - margin;
  }
  // Walk from the lower end: s = 0 there, s = 1 at the other.
  const bool flip = pot[1] < pot[0];
  const std::array<double, 3>& a = v[flip ? 1 : 0];
  const std::array<double, 3>& b = v[flip ? 0 : 1];
  const double pa = pot[flip ? 1 : 0], pb = pot[flip ? 0 : 1];
  double d[3];
  for (int c = 0; c < 3; ++c) d[c] = b[size_t(c)] - a[size_t(c)];
  const double len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  if (!(len2 > 0) || !std::isfinite(len2)) return lowest - margin;
  auto point = [&](double s, double* p) {
    for (int c = 0; c < 3; ++c) p[c] = s == 1 ? b[size_t(c)] : a[size_t(c)] + s * d[c];
  };
  // Covered intervals, each with both (computed) end points inside its ball.
  std::pair<double, double> covered[CoverBalls::kMax];
  int n = 0;
  for (int k = 0; k < balls.count; ++k) {
    if (inner.inner2[k] < 0) continue;
    const std::array<double, 3>& centre = balls.centre[k];
    double w[3];
    for (int c = 0; c < 3; ++c) w[c] = centre[size_t(c)] - a[size_t(c)];
    const double along = (w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / len2;
    const double cx = w[1] * d[2] - w[2] * d[1], cy = w[2] * d[0] - w[0] * d[2],
                 cz = w[0] * d[1] - w[1] * d[0];
    const double h2 = (cx * cx + cy * cy + cz * cz) / len2;  // squared distance to the line
    if (!(inner.inner2[k] > h2)) continue;
    const double half = std::sqrt((inner.inner2[k] - h2) / len2);
    double s1 = std::max(0.0, along - half), s2 = std::min(1.0, along + half);
    bool ok = false;
    for (int attempt = 0; attempt < 4 && s1 < s2; ++attempt) {
      double p1[3], p2[3];
      point(s1, p1);
      point(s2, p2);
      if (inner.holds(balls, k, p1) && inner.holds(balls, k, p2)) {
        ok = true;
        break;
      }
      const double shrink = (s2 - s1) * 1e-12 * std::pow(1e3, attempt);  // 1e-12 .. 1e-3
      if (s1 > 0) s1 += shrink;
      if (s2 < 1) s2 -= shrink;
    }
    if (ok) covered[n++] = {s1, s2};
  }
  for (int i = 1; i < n; ++i)  // insertion sort: a handful of intervals
    for (int j = i; j > 0 && covered[j] < covered[j - 1]; --j)
      std::swap(covered[j], covered[j - 1]);
  // The covered run from s = 0: every free point of the edge has s >= reach, and P rises
  // with s.
  double reach = 0;
  int next = 0;  // the first interval not yet merged into the run
  auto extend = [&] {
    for (; next < n && covered[next].first <= reach; ++next)
      reach = std::max(reach, covered[next].second);
  };
  extend();
  if (certifier && reach < 1) {
    // Certified segments extend the run too: from its end, the longest dyadic step (the rest
    // of the edge, halved down to 1/4096 of it) that the certifier takes, then the balls
    // again. Each step's corners are the run's end and the step's end.
    const double position_error = 64 * kEps * mag;
    auto corner = [&](double s) {
      std::array<double, 3> p;
      point(s, p.data());
      return std::pair<std::array<double, 3>, int32_t>(p, certifier->evaluate(p));
    };
    auto from = corner(reach);
    // A free run end: the free part's minimum is there.
    for (int steps = 0; steps < 64 && reach < 1 && !certifier->free(from.second); ++steps) {
      bool moved = false;
      for (double h = 1 - reach; h >= 1.0 / 4096; h *= 0.5) {
        const double s2 = h == 1 - reach ? 1.0 : reach + h;
        const auto to = corner(s2);
        const std::array<double, 3> at[2] = {from.first, to.first};
        const int32_t handle[2] = {from.second, to.second};
        if (certifier->certifies(handle, at, 2, position_error)) {
          reach = s2, from = to, moved = true;
          break;
        }
      }
      if (!moved) break;
      const double before = reach;
      extend();
      if (reach > before && reach < 1) from = corner(reach);
    }
  }
  if (reach >= 1) return kFullyCovered;  // no free point on the edge
  if (argmin) {
    point(std::min(1.0, reach + 1e-9), argmin->lifted.data());
    argmin->found = true;
  }
  return std::min(highest, pa + reach * (pb - pa)) - margin;
}

}  // namespace ebcs
