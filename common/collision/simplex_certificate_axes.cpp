// The simplex certificate's second claim, per separating axis with a witness for each end of
// each axis (the claim and its proof are in simplex_certificate.h).
#include <cmath>

#include "common/collision/simplex_certificate.h"

namespace ebcs {
namespace {

struct Linear {  // a . p + c
  Vec2 a;
  double c = 0;
};

// Is there a point p of the convex polygon `poly` (counter-clockwise) with
// min_k f_k(p) - margin(p) > need? The maximum of the minimum of n linear functions over a
// convex polygon lies at a vertex, where two of them cross on an edge, or (n = 3) where all
// three are equal; each candidate is tried, and the first above `need` answers. A crossing
// point is computed in floating point and may lie a few ulps off the polygon: that moves
// every f_k by as little, far inside the margin's eps.
template <class Margin>
bool witness_exists(const std::vector<Vec2>& poly, const Linear* f, int n, double need,
                    const Margin& margin) {
  auto value = [&](Vec2 p) {
    double v = INFINITY;
    for (int k = 0; k < n; ++k) v = std::min(v, dot(f[k].a, p) + f[k].c);
    return v - margin(p);
  };
  for (const Vec2& v : poly)
    if (value(v) > need) return true;
  if (n < 2) return false;
  const size_t m = poly.size();
  for (size_t e = 0; e < m; ++e) {
    const Vec2 u = poly[e], d = poly[(e + 1) % m] - u;
    for (int k = 0; k < n; ++k)
      for (int l = k + 1; l < n; ++l) {
        const Vec2 da = f[k].a - f[l].a;
        const double denom = dot(da, d);
        if (denom == 0) continue;
        const double tau = -(dot(da, u) + (f[k].c - f[l].c)) / denom;
        if (tau > 0 && tau < 1 && value(u + tau * d) > need) return true;
      }
  }
  if (n == 3 && m >= 3) {
    const Vec2 r1 = f[0].a - f[1].a, r2 = f[0].a - f[2].a;
    const double b1 = f[1].c - f[0].c, b2 = f[2].c - f[0].c, det = cross(r1, r2);
    if (det != 0) {
      const Vec2 p{(b1 * r2.y - b2 * r1.y) / det, (r1.x * b2 - r2.x * b1) / det};
      bool inside = std::isfinite(p.x) && std::isfinite(p.y);
      for (size_t e = 0; e < m && inside; ++e)
        inside = cross(poly[(e + 1) % m] - poly[e], p - poly[e]) >= 0;
      if (inside && value(p) > need) return true;
    }
  }
  return false;
}

}  // namespace

bool SimplexCertificate::axes_overlap_throughout(size_t i, size_t j,
                                                 const std::array<double, 3>* corners, int n,
                                                 double spread, double position_error) const {
  if (n < 1 || n > 4) return false;
  const std::vector<Vec2>& part = checker_.depth_part_pieces()[i].vertices;
  const std::vector<Vec2>& grip = checker_.depth_gripper_pieces()[j].vertices;
  struct Placed {
    double c, s;
    Vec2 t;
  };
  Placed at[4];
  double reach = 0;  // T: the corners' largest translation distance, widened for rounding
  for (int k = 0; k < n; ++k) {
    const double th = corners[k][2] / theta_scale_;
    at[k] = {std::cos(th), std::sin(th), {corners[k][0], corners[k][1]}};
    for (int l = 0; l < k; ++l) {
      const Vec2 d = at[k].t - at[l].t;
      reach = std::max(reach, std::hypot(d.x, d.y));
    }
  }
  reach = (reach + 2 * position_error) * (1 + 1e-9);
  const double curve = spread * spread / 8 * (1 + 1e-9);
  auto rounding = [&](double lever) { return eps_ + position_error * (1 + lever / theta_scale_); };
  Linear f[4], g[4];
  auto both_ends = [&](const std::vector<Vec2>& witnesses, double lo, double hi, auto margin) {
    for (int k = 0; k < n; ++k) g[k] = {{-f[k].a.x, -f[k].a.y}, -f[k].c};
    return witness_exists(witnesses, f, n, lo, margin) &&
           witness_exists(witnesses, g, n, -hi, margin);
  };
  // G's normals: the part's projection n . (t + R p), witnesses p of P.
  auto part_margin = [&](Vec2 p) {
    const double r = std::hypot(p.x, p.y);
    return r * curve + rounding(r);
  };
  for (const ConvexSide& h : gripper_sides_[j]) {
    for (int k = 0; k < n; ++k)
      f[k] = {{at[k].c * h.n.x + at[k].s * h.n.y, -at[k].s * h.n.x + at[k].c * h.n.y},
              dot(h.n, at[k].t)};
    if (!both_ends(part, h.lo, h.hi, part_margin)) return false;
  }
  // P's normals: G's projection m . R^T (w - t), witnesses w of G.
  auto grip_margin = [&](Vec2 w) {
    double u = 0;
    for (int k = 0; k < n; ++k) {
      const Vec2 d = w - at[k].t;
      u = std::max(u, std::hypot(d.x, d.y));
    }
    return u * curve + reach * spread / 2 * (1 + 1e-9) + rounding(u);
  };
  for (const ConvexSide& h : part_sides_[i]) {
    for (int k = 0; k < n; ++k) {
      const Vec2 rm{at[k].c * h.n.x - at[k].s * h.n.y, at[k].s * h.n.x + at[k].c * h.n.y};
      f[k] = {rm, -dot(rm, at[k].t)};
    }
    if (!both_ends(grip, h.lo, h.hi, grip_margin)) return false;
  }
  return true;
}

}  // namespace ebcs
