// Backend "exact": the translational penetration depth of two convex polygons by the
// separating-axis overlaps. In 2-D the Minkowski difference A - B is a convex polygon whose
// edge normals are exactly the edge normals of A and the negated edge normals of B, so the
// distance from the origin to its boundary (the depth) is the minimum over those normals n of
// its support value, max_A n - min_B n. Taking both orientations of every normal of A and B,
// min(max_A n - min_B n, max_B n - min_A n), covers all of them and adds only directions whose
// overlap is itself an upper bound on the depth, so the minimum is the depth.
//
// Two evaluations of the same formula. Small pairs (at most kSmallPair vertices together:
// the pieces of the paper's parts against those of its grippers) project every vertex on
// every normal: O((na + nb)^2), the reference, bit-for-bit what earlier versions printed.
// Larger pairs use rotating calipers (the checker's pieces of more than 64 vertices enter as
// stand-ins of 64, collision_checker.h, whose pairs the quadratic way made the sampling of an
// 8,000-vertex part 7x slower than that of a 100-vertex one): walking the edges of one polygon in order turns its normal
// counter-clockwise, so the vertex of either polygon extreme along it only moves forward, and
// four pointers find all extremes in O(na + nb) in all. No allocation either way. The
// projections are in floating point, so the result carries a rounding error of a few ulps of
// the coordinates' magnitude (the calipers can stop one vertex early only where consecutive
// projections tie within rounding, which changes the extreme by about that rounding).
#include <cmath>
#include <limits>

#include "common/collision/depth_backends.h"

namespace ebcs {
namespace {

// Below it the quadratic scan costs no more than the calipers' start and climbs (measured
// crossover: about 8 + 4 vertices; 64 + 4 is 5-6x slower than the calipers).
constexpr size_t kSmallPair = 16;

struct Extent {
  double lo, hi;
};

inline Extent project(const Vec2* v, size_t n, double nx, double ny) {
  double lo = nx * v[0].x + ny * v[0].y, hi = lo;
  for (size_t i = 1; i < n; ++i) {
    const double d = nx * v[i].x + ny * v[i].y;
    lo = d < lo ? d : lo;
    hi = d > hi ? d : hi;
  }
  return {lo, hi};
}

// Updates best with the overlap along one (un-normalised, length len) normal; false if it
// separates the pair.
inline bool take_normal(double nx, double ny, double len, const Extent& ea, const Extent& eb,
                        double& best, double& best_nx, double& best_ny) {
  const double move_b_plus = ea.hi - eb.lo;   // translate b by +n
  const double move_b_minus = eb.hi - ea.lo;  // translate b by -n
  const double ov = move_b_plus < move_b_minus ? move_b_plus : move_b_minus;
  if (!(ov > 0)) return false;
  const double d = ov / len;
  if (d < best) {
    best = d;
    const double sign = move_b_plus < move_b_minus ? 1.0 : -1.0;
    best_nx = sign * nx / len;
    best_ny = sign * ny / len;
  }
  return true;
}

// Updates best with the overlaps along the edge normals of p (p is `a` or `b`), projecting
// every vertex. Returns false if some normal separates the pair.
inline bool scan_normals(const Vec2* p, size_t np, const Vec2* a, size_t na, const Vec2* b,
                         size_t nb, double& best, double& best_nx, double& best_ny) {
  for (size_t i = 0; i < np; ++i) {
    const Vec2& s = p[i];
    const Vec2& t = p[i + 1 == np ? 0 : i + 1];
    const double ex = t.x - s.x, ey = t.y - s.y;
    const double len2 = ex * ex + ey * ey;
    if (len2 == 0) continue;  // repeated vertex
    // Un-normalised normal (either orientation; both are tried below).
    const double nx = ey, ny = -ex;
    if (!take_normal(nx, ny, std::sqrt(len2), project(a, na, nx, ny), project(b, nb, nx, ny), best,
                     best_nx, best_ny))
      return false;
  }
  return true;
}

// The vertex of a convex CCW polygon farthest along a direction that only turns
// counter-clockwise between calls (the minimum is the farthest along the opposite direction,
// which turns the same way). Climbing moves on ties too, which is right for a direction about
// to turn further; each call climbs at most n steps, so a degenerate polygon (all vertices on
// one point) cannot loop.
class Caliper {
 public:
  Caliper(const Vec2* v, size_t n) : v_(v), n_(n) {}
  void start(double nx, double ny) {
    double top = value(0, nx, ny);
    i_ = 0;
    for (size_t k = 1; k < n_; ++k) {
      const double d = value(k, nx, ny);
      if (d > top) top = d, i_ = k;
    }
  }
  // The largest projection on (nx, ny).
  double climb(double nx, double ny) {
    double cur = value(i_, nx, ny);
    for (size_t steps = 0; steps < n_; ++steps) {
      const size_t j = i_ + 1 == n_ ? 0 : i_ + 1;
      const double d = value(j, nx, ny);
      if (!(d >= cur)) break;
      i_ = j;
      cur = d;
    }
    return cur;
  }

 private:
  double value(size_t k, double nx, double ny) const { return nx * v_[k].x + ny * v_[k].y; }
  const Vec2* v_;
  size_t n_, i_ = 0;
};

// As scan_normals, with calipers on both polygons.
bool scan_normals_linear(const Vec2* p, size_t np, bool p_is_a, const Vec2* q, size_t nq,
                         double& best, double& best_nx, double& best_ny) {
  Caliper p_hi(p, np), p_lo(p, np), q_hi(q, nq), q_lo(q, nq);
  bool started = false;
  for (size_t i = 0; i < np; ++i) {
    const Vec2& s = p[i];
    const Vec2& t = p[i + 1 == np ? 0 : i + 1];
    const double ex = t.x - s.x, ey = t.y - s.y;
    const double len2 = ex * ex + ey * ey;
    if (len2 == 0) continue;  // repeated vertex
    const double nx = ey, ny = -ex;
    if (!started) {
      p_hi.start(nx, ny);
      p_lo.start(-nx, -ny);
      q_hi.start(nx, ny);
      q_lo.start(-nx, -ny);
      started = true;
    }
    const Extent ep{-p_lo.climb(-nx, -ny), p_hi.climb(nx, ny)};
    const Extent eq{-q_lo.climb(-nx, -ny), q_hi.climb(nx, ny)};
    if (!take_normal(nx, ny, std::sqrt(len2), p_is_a ? ep : eq, p_is_a ? eq : ep, best, best_nx,
                     best_ny))
      return false;
  }
  return true;
}

class ExactDepthBackend final : public PairDepthBackend {
 public:
  const char* name() const override { return "exact"; }
  double depth(const ConvexPiece& a, const ConvexPiece& b) const override {
    return exact_penetration_depth(a, b, nullptr);
  }
};

}  // namespace

double exact_penetration_depth_quadratic(const Vec2* a, size_t na, const Vec2* b, size_t nb,
                                         Vec2* direction) {
  if (na < 3 || nb < 3) return 0;
  double best = std::numeric_limits<double>::infinity();
  double nx = 0, ny = 0;
  if (!scan_normals(a, na, a, na, b, nb, best, nx, ny)) return 0;
  if (!scan_normals(b, nb, a, na, b, nb, best, nx, ny)) return 0;
  if (!(best < std::numeric_limits<double>::infinity())) return 0;  // all edges degenerate
  if (direction) *direction = {nx, ny};
  return best;
}

double exact_penetration_depth_linear(const Vec2* a, size_t na, const Vec2* b, size_t nb,
                                      Vec2* direction) {
  if (na < 3 || nb < 3) return 0;
  double best = std::numeric_limits<double>::infinity();
  double nx = 0, ny = 0;
  if (!scan_normals_linear(a, na, true, b, nb, best, nx, ny)) return 0;
  if (!scan_normals_linear(b, nb, false, a, na, best, nx, ny)) return 0;
  if (!(best < std::numeric_limits<double>::infinity())) return 0;  // all edges degenerate
  if (direction) *direction = {nx, ny};
  return best;
}

double exact_penetration_depth(const Vec2* a, size_t na, const Vec2* b, size_t nb,
                               Vec2* direction) {
  if (na + nb <= kSmallPair)
    return exact_penetration_depth_quadratic(a, na, b, nb, direction);
  return exact_penetration_depth_linear(a, na, b, nb, direction);
}

std::unique_ptr<PairDepthBackend> make_exact_depth_backend() {
  return std::make_unique<ExactDepthBackend>();
}

}  // namespace ebcs
