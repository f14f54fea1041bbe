// Backend "libccd": GJK + EPA (ccdGJKPenetration; never MPR, which over-estimates depth and so
// breaks the lower bound) on the two convex polygons extruded into prisms P x [zlo, zhi]
// (A x [-h, h]; B x [-h, h] or a shifted range on retries, see below).
//
// Why the result is a lower bound on the 2-D depth:
//  * The 3-D Minkowski difference of the prisms is (A - B) x [zlo, zhi] with zlo <= -1.6h and
//    zhi >= 1.6h, whose depth is min(depth_xy, |zlo|, zhi). We take h = kHalfHeightFactor *
//    (largest box side of either polygon) = 2 * size; the 2-D depth never exceeds the smaller
//    polygon's width (<= size), so 1.6h >= 3.2 depth_xy and the top and bottom faces are never the
//    nearest: the 3-D depth is the 2-D depth. A much taller prism (h = 100 or 1000 x the size) is
//    worse, not safer: the polytope's faces become needle-thin and libccd's EPA stops converging
//    (it loops without end on some pairs).
//  * EPA's polytope has support points of the Minkowski difference as vertices and is a closed
//    surface around the origin, so the ray from the origin along the true minimising direction
//    meets one of its faces inside the difference: the distance to the nearest face, which is
//    what ccdGJKPenetration returns, is <= the true depth in exact arithmetic. The EPA tolerance
//    only makes it stop earlier, i.e. lower.
//  * Rounding: the computation runs in doubles on coordinates of magnitude up to L (the
//    polygons' coordinates and h). We subtract kRoundingAllowance * L from the result (and clamp
//    at 0), which is orders of magnitude above the rounding the few dozen flops on the path
//    can accumulate, so the returned value stays below the exact depth. The unit test checks
//    this on 1e5 random pairs against the "exact" backend.
//
// The first direction. With libccd's default first direction (1, 0, 0) and prisms symmetric in
// z, the first support points have z = 0, GJK's simplex starts flat in the z = 0 plane and often
// ends with the origin on one of its faces, which libccd reads as touching contact: depth 0 for
// 23% of the unit test's random overlapping pairs. A skewed first direction with a z component
// brings that to 0.003% (3 in 1e5), and 0.075% on symmetric axis-aligned pairs; the rest are
// symmetric configurations where the origin still lands on a simplex face. For those (result
// below a touching threshold) we retry with other starts, partly with the second prism's z-range
// shifted so the difference is not symmetric about z = 0, and keep the largest result: each
// attempt is a sound lower bound, so their maximum is one. With the retries no overlapping pair
// in the unit tests (depth > 1e-9) comes back as 0. Non-overlapping pairs cost one GJK run.
#include <ccd/ccd.h>
#include <ccd/vec3.h>

#include <algorithm>
#include <cmath>

#include "common/collision/depth_backends.h"

namespace ebcs {
namespace {

constexpr double kHalfHeightFactor = 2.0;
constexpr double kRoundingAllowance = 1e-12;

struct Prism {
  const Vec2* v;
  size_t n;
  double zlo, zhi;
};

void prism_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Prism& p = *static_cast<const Prism*>(obj);
  const double dx = ccdVec3X(dir), dy = ccdVec3Y(dir);
  size_t best = 0;
  double best_d = dx * p.v[0].x + dy * p.v[0].y;
  for (size_t i = 1; i < p.n; ++i) {
    const double d = dx * p.v[i].x + dy * p.v[i].y;
    if (d > best_d) {
      best_d = d;
      best = i;
    }
  }
  ccdVec3Set(out, p.v[best].x, p.v[best].y, ccdVec3Z(dir) >= 0 ? p.zhi : p.zlo);
}

// The attempts, in order: a skewed first direction, and (only if an attempt reports touching
// contact) others, partly with the second prism's z-range shifted so the Minkowski
// difference is no longer symmetric about z = 0. Symmetric inputs (equal y-extents, say) can
// put the origin exactly on a GJK simplex face, which libccd reads as touching contact and
// reports as depth ~0; another start breaks the tie.
struct Attempt {
  double dir[3];
  double b_zlo, b_zhi;  // the second prism's z-range, in units of h
};
constexpr Attempt kAttempts[] = {
    {{0.6434672, 0.3826834, 0.4472136}, -1.0, 1.0},
    {{-0.3115, 0.8337, -0.4561}, -0.7, 1.1},
    {{1.0, 0.0, 0.0}, -1.0, 1.0},
    {{0.2143, -0.6917, 0.6894}, -1.3, 0.6},
};

template <int K>
void attempt_first_dir(const void*, const void*, ccd_vec3_t* dir) {
  ccdVec3Set(dir, kAttempts[K].dir[0], kAttempts[K].dir[1], kAttempts[K].dir[2]);
}
constexpr ccd_first_dir_fn kFirstDirs[] = {attempt_first_dir<0>, attempt_first_dir<1>,
                                           attempt_first_dir<2>, attempt_first_dir<3>};
static_assert(sizeof(kFirstDirs) / sizeof(kFirstDirs[0]) ==
              sizeof(kAttempts) / sizeof(kAttempts[0]));

struct Span {
  double lo_x, hi_x, lo_y, hi_y, max_abs;
};
Span span_of(const Vec2* v, size_t n) {
  Span s{v[0].x, v[0].x, v[0].y, v[0].y, 0};
  for (size_t i = 0; i < n; ++i) {
    s.lo_x = std::min(s.lo_x, v[i].x);
    s.hi_x = std::max(s.hi_x, v[i].x);
    s.lo_y = std::min(s.lo_y, v[i].y);
    s.hi_y = std::max(s.hi_y, v[i].y);
    s.max_abs = std::max({s.max_abs, std::fabs(v[i].x), std::fabs(v[i].y)});
  }
  return s;
}

class CcdDepthBackend final : public PairDepthBackend {
 public:
  const char* name() const override { return "libccd"; }

  double depth(const ConvexPiece& a, const ConvexPiece& b) const override {
    const size_t na = a.vertices.size(), nb = b.vertices.size();
    if (na < 3 || nb < 3) return 0;
    const Span sa = span_of(a.vertices.data(), na), sb = span_of(b.vertices.data(), nb);
    const double size =
        std::max({sa.hi_x - sa.lo_x, sa.hi_y - sa.lo_y, sb.hi_x - sb.lo_x, sb.hi_y - sb.lo_y});
    if (!(size > 0)) return 0;
    const double h = kHalfHeightFactor * size;
    const double scale = std::max({sa.max_abs, sb.max_abs, 2 * h});
    const double allowance = kRoundingAllowance * scale;
    // Below this the result is treated as libccd's touching-contact answer and another start
    // is tried. Each attempt is a sound lower bound, so their maximum is one too.
    const double touching = 1e-9 * size;

    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = prism_support;
    ccd.support2 = prism_support;
    ccd.max_iterations = 1000;  // GJK iterations; libccd's EPA loop has no cap of its own
    // EPA stops when a new support point gains less than this. libccd compares
    // |w| * gain < tol and squared distances < tol (w: the nearest point), so it is a squared
    // length. Much smaller values (1e-16 * size^2) make libccd's EPA loop forever on some
    // pairs; at 1e-10 the early stop costs at most tol / |w| of depth, far below EPA's own
    // inaccuracy (see the unit test's statistics).
    ccd.epa_tolerance = 1e-10 * size * size;

    double best = 0;
    for (size_t k = 0; k < sizeof(kAttempts) / sizeof(kAttempts[0]); ++k) {
      const Prism pa{a.vertices.data(), na, -h, h};
      const Prism pb{b.vertices.data(), nb, kAttempts[k].b_zlo * h, kAttempts[k].b_zhi * h};
      ccd.first_dir = kFirstDirs[k];
      ccd_real_t depth = 0;
      ccd_vec3_t dir, pos;
      const int rc = ccdGJKPenetration(&pa, &pb, &ccd, &depth, &dir, &pos);
      if (rc == -1) break;  // GJK: no intersection (the same for every start)
      if (rc == 0 && std::isfinite(depth)) best = std::max(best, static_cast<double>(depth));
      if (best > touching) break;
    }
    return std::max(0.0, best - allowance);
  }
};

}  // namespace

std::unique_ptr<PairDepthBackend> make_ccd_depth_backend() {
  return std::make_unique<CcdDepthBackend>();
}

}  // namespace ebcs
