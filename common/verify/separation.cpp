// Separation distance and free-ball radius (see separation.h). The hot loop of every checked
// motion: per part piece a bounding-disc test against each gripper piece's box first, and a
// pair is only measured when its disc bound could still lower the current best radius.
#include "common/verify/separation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ebcs {
namespace {

inline double point_segment_distance2(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a, w = p - a;
  const double ee = dot(e, e);
  double t = ee > 0 ? dot(w, e) / ee : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = w.x - t * e.x, dy = w.y - t * e.y;
  return dx * dx + dy * dy;
}

// The largest gap along the outward edge normals of `a` between a and b (> 0: separated).
inline double sat_gap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double best = -std::numeric_limits<double>::infinity();
  const size_t n = a.size();
  for (size_t k = 0; k < n; ++k) {
    const Vec2 p = a[k], e = a[(k + 1) % n] - p;
    const double len = std::hypot(e.x, e.y);
    if (len == 0) continue;
    const Vec2 nrm{e.y / len, -e.x / len};  // outward for CCW
    double gap = std::numeric_limits<double>::infinity();
    for (const Vec2& q : b) gap = std::min(gap, dot(nrm, q - p));
    best = std::max(best, gap);
    if (best > 0) return best;  // separated: the exact distance is measured next
  }
  return best;
}

inline double disc_box_distance(Vec2 c, double r, const BBox& b) {
  const double dx = std::max({b.xmin - c.x, 0.0, c.x - b.xmax});
  const double dy = std::max({b.ymin - c.y, 0.0, c.y - b.ymax});
  return std::max(0.0, std::sqrt(dx * dx + dy * dy) - r);
}

}  // namespace

double convex_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  if (!(sat_gap(a, b) > 0) && !(sat_gap(b, a) > 0)) return 0;  // overlap, touch or too close
  double d2 = std::numeric_limits<double>::infinity();
  const size_t n = a.size(), m = b.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < m; ++j) {
      d2 = std::min(d2, point_segment_distance2(a[i], b[j], b[(j + 1) % m]));
      d2 = std::min(d2, point_segment_distance2(b[j], a[i], a[(i + 1) % n]));
    }
  return std::sqrt(d2);
}

SeparationQuery::SeparationQuery(const CollisionChecker& checker, double theta_scale)
    : checker_(checker), gripper_(checker.gripper_pieces()), s_(theta_scale) {
  rho_ = checker.part_radius();
  const double inv_s2 = 1.0 / (s_ * s_);
  rho_factor_ = std::sqrt(1.0 + rho_ * rho_ * inv_s2);
  inv_rho_factor_ = 1.0 / rho_factor_;
  const std::vector<ConvexPiece>& part_rings = checker.part_rings();
  for (size_t k = 0; k < checker.part_pieces().size(); ++k) {
    const ConvexPiece& p = checker.part_pieces()[k];
    PartPiece pp;
    pp.vertices = p.vertices;
    if (k < part_rings.size()) pp.ring = part_rings[k].vertices;
    const BBox b = bounding_box(p.vertices);
    pp.c = {0.5 * (b.xmin + b.xmax), 0.5 * (b.ymin + b.ymax)};
    double rho_i = 0;
    for (const Vec2& v : p.vertices) {
      pp.r = std::max(pp.r, std::hypot(v.x - pp.c.x, v.y - pp.c.y));
      rho_i = std::max(rho_i, std::hypot(v.x, v.y));
    }
    pp.r *= 1 + 1e-12;
    pp.inv_k = 1.0 / std::sqrt(1.0 + rho_i * rho_i * inv_s2);
    max_vertices_ = std::max(max_vertices_, p.vertices.size());
    part_.push_back(std::move(pp));
  }
  for (ConvexPiece& g : gripper_) {
    g.box = bounding_box(g.vertices);
    for (const Vec2& v : g.vertices)
      gripper_extent_ = std::max({gripper_extent_, std::fabs(v.x), std::fabs(v.y)});
  }
  gripper_box_ = union_box(gripper_);
  gripper_rings_.assign(gripper_.size(), {});
  for (size_t j = 0; j < gripper_.size() && j < checker.gripper_rings().size(); ++j)
    gripper_rings_[j] = checker.gripper_rings()[j].vertices;
}

double SeparationQuery::free_radius(const Pose& q, double cap) const {
  if (!(cap > 0)) return 0;
  if (gripper_.empty() || part_.empty()) return cap;
  // No absolute term: rho > 0, and a scene scaled by k gets k times the margin.
  const double margin =
      kRelativeMargin * (std::fabs(q.x) + std::fabs(q.y) + rho_ + gripper_extent_);
  // The whole part is within rho of (x, y): far from the gripper's box, nothing to measure.
  if ((disc_box_distance({q.x, q.y}, rho_ * (1 + 1e-12), gripper_box_) - margin) *
          inv_rho_factor_ >=
      cap)
    return cap;
  const double c = std::cos(q.theta), s = std::sin(q.theta);
  double best = cap;  // in radius units
  thread_local std::vector<Vec2> placed, placed_ring;
  if (placed.capacity() < max_vertices_) placed.reserve(max_vertices_);
  auto place = [&](const std::vector<Vec2>& from, std::vector<Vec2>& to) {
    to.resize(from.size());
    for (size_t k = 0; k < from.size(); ++k) {
      const Vec2 v = from[k];
      to[k] = {c * v.x - s * v.y + q.x, s * v.x + c * v.y + q.y};
    }
  };
  for (const PartPiece& p : part_) {
    const Vec2 dc{c * p.c.x - s * p.c.y + q.x, s * p.c.x + c * p.c.y + q.y};
    if ((disc_box_distance(dc, p.r, gripper_box_) - margin) * p.inv_k >= best) continue;
    bool is_placed = false, ring_placed = false;
    for (size_t j = 0; j < gripper_.size(); ++j) {
      const ConvexPiece& g = gripper_[j];
      if ((disc_box_distance(dc, p.r, g.box) - margin) * p.inv_k >= best) continue;
      const std::vector<Vec2>& g_ring = gripper_rings_[j];
      if (!p.ring.empty() || !g_ring.empty()) {
        // The rings' distance (a piece without one stands for itself) is at most the
        // pieces': if it cannot lower the radius, neither can the exact one.
        const std::vector<Vec2>* a = &placed_ring;
        if (!p.ring.empty()) {
          if (!ring_placed) place(p.ring, placed_ring), ring_placed = true;
        } else {
          if (!is_placed) place(p.vertices, placed), is_placed = true;
          a = &placed;
        }
        const std::vector<Vec2>& b = g_ring.empty() ? g.vertices : g_ring;
        work_ += int64_t(a->size() * b.size());
        const double d_ring = convex_distance(*a, b) - margin;
        if (d_ring * p.inv_k >= best) continue;
      }
      if (!is_placed) place(p.vertices, placed), is_placed = true;
      work_ += int64_t(placed.size() * g.vertices.size());
      const double d = convex_distance(placed, g.vertices) - margin;
      if (!(d > 0)) return 0;
      best = std::min(best, d * p.inv_k);
    }
  }
  return best;
}

}  // namespace ebcs
