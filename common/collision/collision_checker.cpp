// The collision checker: places the part's convex pieces at a pose, rejects pairs by bounding
// discs and boxes, decides overlap exactly (convex_interiors_overlap) and asks the depth backend
// for the depth of each overlapping pair.
//
// Placement is one fixed formula (place_point) shared by place_pieces, in_collision and
// penetration_depth, so all three see bit-identical placed coordinates; the exact overlap
// decision is then exact for those coordinates, and penetration_depth(q) > 0 only where
// in_collision(q).
//
// Thread safety: every method is const and the only scratch storage is thread_local.
#include "common/collision/collision_checker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "common/collision/depth_backends.h"
#include "common/geometry/shape_io.h"

namespace ebcs {
namespace {

inline Vec2 place_point(double c, double s, const Pose& q, const Vec2& p) {
  return {c * p.x - s * p.y + q.x, s * p.x + c * p.y + q.y};
}

// Could a disc of radius r around (cx, cy) meet the open box? Conservative: the radius is
// padded by far more than the rounding of the placement, so a pair whose placed pieces have
// overlapping interiors is never rejected.
inline bool disc_may_hit_box(double cx, double cy, double r, const BBox& b) {
  const double pad = 1e-12 * (1.0 + std::fabs(cx) + std::fabs(cy) + r);
  const double dx = std::max({b.xmin - cx, 0.0, cx - b.xmax});
  const double dy = std::max({b.ymin - cy, 0.0, cy - b.ymax});
  const double rr = r + pad;
  return dx * dx + dy * dy < rr * rr;
}

// The largest coordinate magnitude of two pieces' boxes: the M that the depth's rounding is
// measured in (depth_settles_overlap, depth_upper_bound).
inline double box_magnitude(const ConvexPiece& a, const ConvexPiece& b) {
  return std::max({std::fabs(a.box.xmin), std::fabs(a.box.xmax), std::fabs(a.box.ymin),
                   std::fabs(a.box.ymax), std::fabs(b.box.xmin), std::fabs(b.box.xmax),
                   std::fabs(b.box.ymin), std::fabs(b.box.ymax)});
}

}  // namespace

std::vector<ConvexPiece> place_pieces(const std::vector<ConvexPiece>& pieces, const Pose& q) {
  const double c = std::cos(q.theta), s = std::sin(q.theta);
  std::vector<ConvexPiece> out(pieces.size());
  for (size_t i = 0; i < pieces.size(); ++i) {
    out[i].vertices.resize(pieces[i].vertices.size());
    for (size_t k = 0; k < pieces[i].vertices.size(); ++k)
      out[i].vertices[k] = place_point(c, s, q, pieces[i].vertices[k]);
    out[i].box = bounding_box(out[i].vertices);
  }
  return out;
}

std::vector<std::string> depth_backend_names() { return {"exact", "libccd"}; }

std::unique_ptr<PairDepthBackend> make_depth_backend(const std::string& name) {
  if (name == "exact") return make_exact_depth_backend();
  if (name == "libccd") return make_ccd_depth_backend();
  std::string list;
  for (const std::string& n : depth_backend_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown penetration-depth backend '" + name + "' (known: " + list +
                              ")");
}

CollisionChecker::CollisionChecker(std::vector<ConvexPiece> part, std::vector<ConvexPiece> gripper,
                                   const std::string& depth_backend)
    : part_(std::move(part)),
      gripper_(std::move(gripper)),
      backend_(make_depth_backend(depth_backend)),
      exact_depth_(std::string(backend_->name()) == "exact") {
  for (ConvexPiece& p : part_) p.box = bounding_box(p.vertices);
  for (ConvexPiece& g : gripper_) g.box = bounding_box(g.vertices);
  gripper_box_ = union_box(gripper_);
  part_discs_.reserve(part_.size());
  for (const ConvexPiece& p : part_) {
    Disc d;
    d.c = {0.5 * (p.box.xmin + p.box.xmax), 0.5 * (p.box.ymin + p.box.ymax)};
    for (const Vec2& v : p.vertices) {
      d.r = std::max(d.r, std::hypot(v.x - d.c.x, v.y - d.c.y));
      part_radius_ = std::max(part_radius_, std::hypot(v.x, v.y));
    }
    part_discs_.push_back(d);
    max_piece_vertices_ = std::max(max_piece_vertices_, p.vertices.size());
  }
  // Stand-ins for large pieces. The circumscribed ring's margin is far above the rounding of
  // a placement (a few ulps of |q| + rho, and a pose that passes the disc test has |q| within
  // the gripper's coordinates plus rho) and scales with the scene.
  double scene = 2 * part_radius_;
  if (!gripper_.empty())
    scene += std::max({std::fabs(gripper_box_.xmin), std::fabs(gripper_box_.xmax),
                       std::fabs(gripper_box_.ymin), std::fabs(gripper_box_.ymax)});
  const double margin = 1e-10 * scene;
  const auto stand_ins = [&](const std::vector<ConvexPiece>& pieces,
                             std::vector<ConvexPiece>& inner, std::vector<ConvexPiece>& outer,
                             std::vector<char>& large) {
    inner = pieces;
    outer.assign(pieces.size(), ConvexPiece());
    large.assign(pieces.size(), 0);
    for (size_t k = 0; k < pieces.size(); ++k) {
      const std::vector<Vec2>& v = pieces[k].vertices;
      if (v.size() <= kMaxDepthVertices) continue;
      const std::vector<size_t> subset = inscribed_vertex_subset(v, kMaxDepthVertices);
      if (subset.size() < 3) continue;  // no interior to speak of: keep the piece
      large[k] = 1;
      inner[k].vertices.clear();
      for (size_t i : subset) inner[k].vertices.push_back(v[i]);
      inner[k].box = bounding_box(inner[k].vertices);
      outer[k].vertices = circumscribed_polygon(v, subset, margin);
      if (!outer[k].vertices.empty()) outer[k].box = bounding_box(outer[k].vertices);
    }
  };
  stand_ins(part_, part_inner_, part_outer_, part_large_);
  stand_ins(gripper_, gripper_inner_, gripper_outer_, gripper_large_);
  for (const ConvexPiece& p : part_inner_)
    rotation_lipschitz_.push_back(support_rotation_lipschitz(p.vertices));
}

CollisionChecker::~CollisionChecker() = default;

bool CollisionChecker::depth_settles_overlap(double depth, const ConvexPiece& a,
                                             const ConvexPiece& b) {
  return depth > kOverlapSettledBy * box_magnitude(a, b);
}

// The penetration depth is the shortest translation that separates the pieces: over all
// directions u, the least of min(a.hi - b.lo, b.hi - a.lo) of their projections on u (the
// shorter way to push one past the other; more than the projections' common part where one
// contains the other). So it is at most that along x or along y, which their boxes give
// exactly (each box side is a vertex coordinate). The exact backend computes it over the edge
// normals with an error of a few ulps of M, the largest coordinate magnitude
// (depth_settles_overlap's argument); 64 eps M more bounds the computed depth too.
double CollisionChecker::depth_upper_bound(const ConvexPiece& a, const ConvexPiece& b) {
  const double ox = std::min(a.box.xmax - b.box.xmin, b.box.xmax - a.box.xmin);
  const double oy = std::min(a.box.ymax - b.box.ymin, b.box.ymax - a.box.ymin);
  return std::max(0.0, std::min(ox, oy)) +
         64 * std::numeric_limits<double>::epsilon() * box_magnitude(a, b);
}

// Calls visit(placed_part_piece, gripper_piece, i, j) for each pair whose interiors overlap,
// with the pieces the depth is computed on (the inscribed stand-ins of large pieces), until
// visit returns true (then returns true). With kDepth, visit(a, b, i, j, d) is also given
// d = backend depth(a, b).
//
// Whether a pair overlaps is always decided exactly for the exact pieces. For a pair with a
// large piece the stand-ins settle it first where they can: the placed inscribed stand-in's
// vertices are some of the placed piece's own vertices, bit for bit (one placement formula),
// so if the stand-ins' interiors overlap, the pieces' do; the circumscribed ring contains the
// piece with a margin that survives the placement's rounding, so if the rings' interiors do
// not overlap, the pieces' do not. Only the poses in between place the whole piece. The
// stand-ins are tried before the rings: most pairs that get this far overlap (while sampling
// a part of 8,000 vertices, 73% of them, and their stand-ins all did), and then the ring's
// test is not needed; the pairs visited, and what visit is given, are the same in either order.
//
// With kDepth and the exact depth backend the depth is taken first, and a depth above
// depth_settles_overlap's margin settles that the pair's interiors overlap without the exact
// test (see there): the same pairs are visited, with the same depths, and the test, which
// cost as much as the depth, is left to the pairs that barely overlap or do not.
//
// skip (kDepth, exact backend only: libccd's depth is not bounded by the boxes) may leave a
// pair out before its depth is taken, given depth_upper_bound of the pieces the depth is
// taken on (0 for stand-ins whose boxes do not overlap: their depth is 0).
template <bool kDepth, class Visit, class Skip>
bool CollisionChecker::for_each_overlapping_pair(const Pose& q, Visit&& visit, Skip skip) const {
  // Only a visitor that skips pays for the bound (the others' pairs are all visited).
  constexpr bool kSkips = kDepth && !std::is_same_v<Skip, NoSkip>;
  if (gripper_.empty() || part_.empty()) return false;
  if (!disc_may_hit_box(q.x, q.y, part_radius_, gripper_box_)) return false;
  const double c = std::cos(q.theta), s = std::sin(q.theta);
  thread_local ConvexPiece placed, placed_inner, placed_outer;
  if (placed.vertices.capacity() < max_piece_vertices_)
    placed.vertices.reserve(max_piece_vertices_);
  const auto place = [&](const ConvexPiece& src, ConvexPiece& dst) {
    dst.vertices.resize(src.vertices.size());
    for (size_t k = 0; k < src.vertices.size(); ++k)
      dst.vertices[k] = place_point(c, s, q, src.vertices[k]);
    dst.box = bounding_box(dst.vertices);
  };
  // The depth of a pair whose boxes overlap, when it settles their overlap (else -1 with
  // settled false); -1 without kDepth.
  const auto depth_first = [&](const ConvexPiece& a, const ConvexPiece& b, bool& settled) {
    settled = false;
    if (!kDepth || !exact_depth_) return -1.0;
    const double d = backend_->depth(a, b);
    settled = depth_settles_overlap(d, a, b);
    return d;
  };
  const auto call = [&](const ConvexPiece& a, const ConvexPiece& b, size_t i, size_t j, double d) {
    if constexpr (kDepth) {
      return visit(a, b, i, j, d >= 0 ? d : backend_->depth(a, b));
    } else {
      (void)d;
      return visit(a, b, i, j);
    }
  };
  for (size_t i = 0; i < part_.size(); ++i) {
    const Disc& d = part_discs_[i];
    const Vec2 dc = place_point(c, s, q, d.c);
    if (!disc_may_hit_box(dc.x, dc.y, d.r, gripper_box_)) continue;
    bool is_placed = false, inner_placed = false, outer_placed = false;
    const auto exact = [&]() -> const ConvexPiece& {
      if (!is_placed) place(part_[i], placed), is_placed = true;
      return placed;
    };
    for (size_t j = 0; j < gripper_.size(); ++j) {
      const ConvexPiece& g = gripper_[j];
      if (!disc_may_hit_box(dc.x, dc.y, d.r, g.box)) continue;
      bool settled = false;
      if (!part_large_[i] && !gripper_large_[j]) {
        const ConvexPiece& p = exact();
        if (!p.box.overlaps(g.box)) continue;
        if (kSkips && exact_depth_ && skip(i, depth_upper_bound(p, g))) continue;
        const double depth = depth_first(p, g, settled);
        if (!settled && !convex_interiors_overlap(p, g)) continue;
        if (call(p, g, i, j, depth)) return true;
        continue;
      }
      const ConvexPiece* p_in = nullptr;
      if (part_large_[i]) {
        if (!inner_placed) place(part_inner_[i], placed_inner), inner_placed = true;
        p_in = &placed_inner;
      } else {
        p_in = &exact();
      }
      const ConvexPiece& g_in = gripper_inner_[j];
      const bool boxes = p_in->box.overlaps(g_in.box);
      if (kSkips && exact_depth_ && skip(i, boxes ? depth_upper_bound(*p_in, g_in) : 0.0)) continue;
      const double depth = boxes ? depth_first(*p_in, g_in, settled) : -1.0;
      if (!settled && !(boxes && convex_interiors_overlap(*p_in, g_in))) {
        const ConvexPiece* p_out = nullptr;
        if (part_large_[i] && !part_outer_[i].vertices.empty()) {
          if (!outer_placed) place(part_outer_[i], placed_outer), outer_placed = true;
          p_out = &placed_outer;
        } else {
          p_out = &exact();
        }
        const ConvexPiece& g_out = gripper_outer_[j].vertices.empty() ? g : gripper_outer_[j];
        if (!p_out->box.overlaps(g_out.box) || !convex_interiors_overlap(*p_out, g_out)) continue;
        const ConvexPiece& p = exact();
        if (!p.box.overlaps(g.box) || !convex_interiors_overlap(p, g)) continue;
      }
      if (call(*p_in, g_in, i, j, depth)) return true;
    }
  }
  return false;
}

bool CollisionChecker::in_collision(const Pose& q) const {
  return for_each_overlapping_pair<false>(
      q, [](const ConvexPiece&, const ConvexPiece&, size_t, size_t) { return true; });
}

double CollisionChecker::penetration_depth(const Pose& q) const {
  double best = 0;
  for_each_overlapping_pair<true>(
      q,
      [&](const ConvexPiece&, const ConvexPiece&, size_t, size_t, double d) {
        best = std::max(best, d);
        return false;
      },
      [&](size_t, double upper) { return upper <= best; });  // cannot raise the maximum
  return best;
}

CollisionChecker::DepthAndClearance CollisionChecker::depth_and_clearance(
    const Pose& q, double theta_scale, double eps, bool per_piece_rotation) const {
  DepthAndClearance out;
  const double inv_s2 = 1.0 / (theta_scale * theta_scale);
  const double rho_factor = 1.0 / std::sqrt(1.0 + part_radius_ * part_radius_ * inv_s2);
  const auto factor = [&](size_t i) {
    const double lam = rotation_lipschitz_[i];
    return per_piece_rotation ? 1.0 / std::sqrt(1.0 + lam * lam * inv_s2) : rho_factor;
  };
  for_each_overlapping_pair<true>(
      q,
      [&](const ConvexPiece&, const ConvexPiece&, size_t i, size_t, double d) {
        out.depth = std::max(out.depth, d);
        if (d - eps > 0) out.clearance = std::max(out.clearance, (d - eps) * factor(i));
        return false;
      },
      // A pair whose depth is at most `upper` raises neither maximum (both are monotone in
      // the depth, in floating point too): the same depth and clearance, bit for bit.
      [&](size_t i, double upper) {
        return upper <= out.depth &&
               (!(upper - eps > 0) || (upper - eps) * factor(i) <= out.clearance);
      });
  return out;
}

double CollisionChecker::wall_thickness(const Pose& q) const {
  double best = 0, thickness = INFINITY;
  for_each_overlapping_pair<false>(q, [&](const ConvexPiece& a, const ConvexPiece& b, size_t,
                                          size_t) {
    Vec2 u{0, 0};
    const double d = exact_penetration_depth(a.vertices.data(), a.vertices.size(), b.vertices.data(),
                                             b.vertices.size(), &u);
    if (d > best && (u.x != 0 || u.y != 0)) {
      auto width = [&](const ConvexPiece& p) {
        const Projection w = projection(p.vertices, u);
        return w.hi - w.lo;
      };
      best = d;
      thickness = width(a) + width(b);
    }
    return false;
  });
  return thickness;
}

void CollisionChecker::pair_depths(const Pose& q, std::vector<PairDepth>& out) const {
  out.clear();
  for_each_overlapping_pair<true>(
      q, [&](const ConvexPiece&, const ConvexPiece&, size_t i, size_t j, double d) {
        out.push_back({int32_t(i), int32_t(j), d});
        return false;
      });
}

}  // namespace ebcs
