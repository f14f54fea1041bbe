// Backend "exact": the translational penetration depth of two convex polygons by the
// separating-axis overlaps. In 2-D the Minkowski difference A - B is a convex polygon whose
// edge normals are exactly the edge normals of A and the negated edge normals of B, so the
// distance from the origin to its boundary (the depth) is the minimum over those normals n of
// its support value, max_A n - min_B n. Taking both orientations of every normal of A and B,
// min(max_A n - min_B n, max_B n - min_A n), covers all of them and adds only directions whose
// overlap is itself an upper bound on the depth, so the minimum is the depth.
//
// Cost O((na + nb)^2) dot products, no allocation. The projections are in floating point, so the
// result carries a rounding error of a few ulps of the coordinates' magnitude.
#include <cmath>
#include <limits>

#include "common/collision/depth_backends.h"

namespace ebcs {
namespace {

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

// Updates best with the overlaps along the edge normals of p (p is `a` if p_is_a).
// Returns false if some normal separates the pair.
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
    const Extent ea = project(a, na, nx, ny);
    const Extent eb = project(b, nb, nx, ny);
    const double move_b_plus = ea.hi - eb.lo;   // translate b by +n
    const double move_b_minus = eb.hi - ea.lo;  // translate b by -n
    const double ov = move_b_plus < move_b_minus ? move_b_plus : move_b_minus;
    if (!(ov > 0)) return false;
    const double len = std::sqrt(len2);
    const double d = ov / len;
    if (d < best) {
      best = d;
      const double sign = move_b_plus < move_b_minus ? 1.0 : -1.0;
      best_nx = sign * nx / len;
      best_ny = sign * ny / len;
    }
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

double exact_penetration_depth(const Vec2* a, size_t na, const Vec2* b, size_t nb,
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

std::unique_ptr<PairDepthBackend> make_exact_depth_backend() {
  return std::make_unique<ExactDepthBackend>();
}

}  // namespace ebcs
