#pragma once
// The one collision and penetration-depth service (OMPL's validity checker, in spirit):
// sampling, cage extraction, reachability and verification all ask it and never reach into
// geometry libraries themselves. Immutable after construction, so it is thread-safe.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/geometry/shape.h"

namespace ebcs {

// Translational penetration depth of two overlapping convex polygons (CCW). A backend must
// never return more than the exact depth; it returns 0 when the pieces do not overlap.
class PairDepthBackend {
 public:
  virtual ~PairDepthBackend() = default;
  virtual const char* name() const = 0;
  virtual double depth(const ConvexPiece& a, const ConvexPiece& b) const = 0;
};

// "exact": minimum overlap over all edge normals (exact for convex polygons in 2-D).
// "libccd": GJK+EPA on thin extruded prisms, double precision, skewed first direction.
std::unique_ptr<PairDepthBackend> make_depth_backend(const std::string& name);
std::vector<std::string> depth_backend_names();
constexpr const char* kDefaultDepthBackend = "exact";

// Exact interior-overlap test of two convex polygons (touching is not overlap), on CGAL's
// exact predicates over the given double coordinates.
bool convex_interiors_overlap(const ConvexPiece& a, const ConvexPiece& b);

// The part's pieces placed at pose q: R(theta) p + (x, y), with their boxes.
std::vector<ConvexPiece> place_pieces(const std::vector<ConvexPiece>& pieces, const Pose& q);

class CollisionChecker {
 public:
  // part: pieces in the part's rotation frame. gripper: pieces in the gripper frame.
  CollisionChecker(std::vector<ConvexPiece> part, std::vector<ConvexPiece> gripper,
                   const std::string& depth_backend = kDefaultDepthBackend);
  ~CollisionChecker();

  // Exact: do the interiors of the placed part and the gripper overlap?
  bool in_collision(const Pose& q) const;
  // Lower bound on the translational penetration depth at q (Zhang et al.): the max over
  // overlapping convex pairs of their depth; 0 if not in collision. A piece with more than
  // kMaxDepthVertices vertices (part or gripper) enters the depth as its inscribed stand-in
  // (depth_part_pieces(), depth_gripper_pieces()): a subset of its vertices, whose hull lies
  // inside the piece, so every translation that separates the pieces separates the stand-ins
  // and their depth is never larger. This bounds the depth's cost per pair; in_collision,
  // corridor_free and the pieces reported by part_pieces() stay exact.
  double penetration_depth(const Pose& q) const;
  // The sound lifted ball radius before the shrink factor nu (docs/design.md, "Sampling and the
  // ball radius"): max over overlapping pairs (i, j) of max(d_ij - eps, 0) / sqrt(1 + lambda_i^2 /
  // s^2), where d_ij is the pair's depth and lambda_i bounds how fast part piece i's support
  // function changes under rotation about the part origin. A motion (dt, dtheta) changes the
  // pair's overlap along any direction by at most |dt| + lambda_i |dtheta|
  // <= sqrt(1 + lambda_i^2 / s^2) |(dt, s dtheta)|, so the pair, and the pose, stay in
  // collision inside the ball. lambda_i <= the piece's largest vertex distance <= rho, so
  // this is never smaller than docs/design.md's depth / sqrt(1 + rho^2 / s^2); with
  // per_piece_rotation = false every lambda_i is rho and the result is exactly that formula.
  struct DepthAndClearance {
    double depth = 0;      // max pair depth (penetration_depth)
    double clearance = 0;  // the radius above, before nu
  };
  DepthAndClearance depth_and_clearance(const Pose& q, double theta_scale, double eps,
                                        bool per_piece_rotation) const;
  // lambda_i of each part piece (see above), computed on the piece the depth is computed on
  // (its inscribed stand-in when it has one). Not the whole piece's lambda: a stand-in's normal
  // cones are wider (a fine circle centred on the origin has lambda about R pi / n, its 64-gon
  // about R pi / 64), and the bound must hold for the polygon whose depth is used.
  const std::vector<double>& rotation_lipschitz() const { return rotation_lipschitz_; }
  // Every overlapping pair at q (part piece, gripper piece) with its depth as
  // penetration_depth takes it (on the depth pieces), in the order the pairs are visited
  // (part piece, then gripper piece, ascending). The simplex certificate's input
  // (common/collision/simplex_certificate.h).
  struct PairDepth {
    int32_t part = 0, gripper = 0;
    double depth = 0;
  };
  void pair_depths(const Pose& q, std::vector<PairDepth>& out) const;
  double part_radius() const { return part_radius_; }

  // How thick the collision space is at q, across: for the deepest overlapping pair (on the
  // depth pieces), the length of the line of translations q + s u (s real, u the direction of
  // its exact penetration depth) that keep the pair overlapping, width_a(u) + width_b(u) (for
  // convex pieces that set is one interval). Where it is small against the samples' spacing
  // the balls cannot close the wall (a thin part against a thin finger). +inf when q is free.
  // Only steers where samples are drawn (refinement), never a bound.
  double wall_thickness(const Pose& q) const;

  // Pushing reachability: is the straight corridor q + t d, t >= 0 (fixed theta) free, i.e.
  // does the part placed at q, swept along direction d until it is past the gripper, touch
  // the gripper's interior nowhere? Exact: the swept region of each convex piece is the
  // convex hull of the piece and its translate (corridor_cgal.cpp), tested against every
  // gripper piece with the exact interior-overlap test.
  bool corridor_free(const Pose& q, Vec2 d) const;

  const std::vector<ConvexPiece>& part_pieces() const { return part_; }
  const std::vector<ConvexPiece>& gripper_pieces() const { return gripper_; }
  // The pieces depths are computed on (part frame / gripper frame): piece k itself when it has
  // at most kMaxDepthVertices vertices, else its inscribed stand-in.
  static constexpr size_t kMaxDepthVertices = 64;
  const std::vector<ConvexPiece>& depth_part_pieces() const { return part_inner_; }
  const std::vector<ConvexPiece>& depth_gripper_pieces() const { return gripper_inner_; }
  const PairDepthBackend& backend() const { return *backend_; }
  // The circumscribed rings of the pieces with more than kMaxDepthVertices vertices (same
  // index as part_pieces() / gripper_pieces(); no vertices for the others, or where none could
  // be made): each contains its piece with a margin far above a placement's rounding, so a
  // distance to a ring is never above the distance to its piece.
  const std::vector<ConvexPiece>& part_rings() const { return part_outer_; }
  const std::vector<ConvexPiece>& gripper_rings() const { return gripper_outer_; }

  // Whether the "exact" backend's depth of two convex pieces (with their boxes) shows that
  // their interiors overlap, as convex_interiors_overlap would decide on the same coordinates:
  // depth > kOverlapSettledBy M, M the largest coordinate magnitude of either box. The depth is
  // the least overlap found along the pieces' edge normals (depth_exact.cpp), each computed
  // with an error of a few ulps of M: from the projections, their difference, the normals'
  // own rounding (an error of an ulp in a normal's direction moves a projection by about an
  // ulp of M), and the calipers, whose extremes are off only where projections tie within
  // rounding. 1e-12 M is thousands of those: the true overlap along every edge normal of
  // either piece is then positive, so no edge weakly separates them and, by the
  // separating-axis theorem (overlap_cgal.cpp), their interiors overlap. A piece with no
  // interior has a zero overlap along its own normals and never passes.
  static constexpr double kOverlapSettledBy = 1e-12;
  static bool depth_settles_overlap(double depth, const ConvexPiece& a, const ConvexPiece& b);
  // An upper bound on the exact backend's depth of two placed pieces whose boxes overlap, from
  // the boxes alone: what the visitors that only take a maximum (penetration_depth,
  // depth_and_clearance) skip a pair's depth by.
  static double depth_upper_bound(const ConvexPiece& a, const ConvexPiece& b);

 private:
  // Bounding disc of one part piece in the part frame (for quick rejection).
  struct Disc {
    Vec2 c;
    double r = 0;
  };
  struct NoSkip {
    bool operator()(size_t, double) const { return false; }
  };
  // skip(i, upper): with kDepth and the exact backend, asked before a pair's depth with an
  // upper bound on it (i: the part piece); true leaves the pair out (not visited). For the
  // visitors that only take a maximum: a pair that cannot raise it needs no depth.
  template <bool kDepth, class Visit, class Skip = NoSkip>
  bool for_each_overlapping_pair(const Pose& q, Visit&& visit, Skip skip = {}) const;

  std::vector<ConvexPiece> part_;
  std::vector<ConvexPiece> gripper_;
  BBox gripper_box_;
  std::unique_ptr<PairDepthBackend> backend_;
  bool exact_depth_ = false;      // the backend is "exact" (depth_settles_overlap applies)
  std::vector<Disc> part_discs_;  // one per part piece
  double part_radius_ = 0;        // max distance from the part origin to a part vertex
  size_t max_piece_vertices_ = 0;
  std::vector<double> rotation_lipschitz_;  // one per part piece
  // Pieces with more than kMaxDepthVertices vertices: the inscribed stand-in (else a copy of
  // the piece) and a circumscribed ring (else empty), which settle most overlap tests with a
  // bounded number of vertices before the exact piece is placed (for_each_overlapping_pair).
  std::vector<ConvexPiece> part_inner_, gripper_inner_, part_outer_, gripper_outer_;
  std::vector<char> part_large_, gripper_large_;
};

}  // namespace ebcs
