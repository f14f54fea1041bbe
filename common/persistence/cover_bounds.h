#pragma once
// Certified lower bounds of the potential over the free part of one edge or triangle: the
// simplex minus closed balls known to lie in the collision space (its vertices' balls and
// those of nearby vertices). Used by FiltrationValues::kCovered.
//
// Why edges and triangles: a free path from a void to the outside crosses tetrahedra through
// triangles, and a tetrahedron's value is never above its faces', so the escape level of a
// cage is the value of some triangle or, through the lowering to faces, of some edge. The
// cone bound of ball_aware_simplex_bound only uses the lowest vertex's ball; at a narrow
// passage the free part of a triangle is the small gap its balls leave in its middle, and
// the part of an edge between its two balls is often covered by the balls of the vertices
// around it.
//
// Triangles (branch and bound, exact in its tiling): the triangle is split into four by its
// edge midpoints, recursively, in barycentric coordinates that are dyadic and therefore exact
// in double, so the sub-triangles tile the triangle exactly. A sub-triangle whose three
// corners lie in one ball lies in it (a ball is convex): it holds no free pose and is dropped.
// The potential is linear, so over a sub-triangle it is at least its lowest corner's. The
// lowest sub-triangle that is not dropped is split next (best first); the bound is the lowest
// corner value of the lowest sub-triangle left when that one is `max_depth` splits deep, the
// work budget is spent, or it reaches `stop_at` (no higher bound is needed).
//
// Edges (exact intervals): each ball covers an interval [t1, t2] of the edge's parameter,
// computed in double and kept only when both end points pass the same point-in-ball test as
// the triangles' corners (so the true segment between them is in the ball); the bound is the
// potential at the end of the covered run that starts at the edge's lower vertex.
//
// With a certifier (escape carving's), a sub-triangle the certifier vouches for is dropped
// too (tested as it is popped, its corners evaluated once each), and an edge's covered run
// also grows by certified dyadic steps from its end. A corner the certifier finds free caps
// the search: the bound needs to go no higher than its potential.
//
// Fully covered: if nothing is left free the bound is kFullyCovered (+inf). The minimum of P
// over an empty free part is +inf, so it is the exact value, and it is what a simplex of A
// gets: no free path crosses it. (It used to be the highest vertex potential, which is sound
// too but let a cage's component leave through a triangle that lies wholly in the collision
// space: on obj7 in the Zymark gripper at 50,000 samples, the best cage's escape triangle was
// one such.) The filtration lowers the value to the simplex's faces as for every other value,
// so a covered triangle with a free edge still enters with that edge.
//
// Rounding: a point counts as inside a ball only when its computed distance is below the
// radius by a margin that covers the error of the computed point and centre (each lifted
// coordinate rounded a few times at magnitude M: 64 eps M in all, far above it) plus 1e-12 of
// the radius for the distance itself; so the true point is in the true closed ball. Potentials
// are interpolated from the vertex potentials as computed (as every value rule takes them),
// and the result is lowered by 32 eps + 1e-12 of their magnitude for the interpolation's
// rounding (a few eps of it), and by 4 eps |g| M like ball_aware_simplex_bound; no absolute
// term, so a scene scaled by k gets k times the bound.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace ebcs {

// The bound of an edge or triangle that the balls cover whole (no free pose in the closed
// simplex).
constexpr double kFullyCovered = std::numeric_limits<double>::infinity();

// Closed balls that lie in the collision space; radius 0 holds nothing. Balls beyond kMax are
// left out (fewer balls: a lower, still sound bound). kMax leaves room for the balls that
// escape carving adds (common/cages/escape_carving.h) beside the 5 or so of a simplex.
struct CoverBalls {
  static constexpr int kMax = 64;
  std::array<double, 3> centre[kMax];
  double radius[kMax];
  int count = 0;
  void add(const std::array<double, 3>& c, double r) {
    if (count < kMax) centre[count] = c, radius[count++] = r;
  }
};

struct TriangleCoverBudget {
  int max_depth = 7;         // splits; the sub-triangles' edges are 1/128 of the triangle's
  size_t max_splits = 2000;  // sub-triangles split before the bound is taken as it stands
};

// Where the bound was decided: a point of the simplex (lifted, in the simplex's frame) at or
// near the lowest free spot left, outside every ball as far as the bound could tell (for a
// triangle the lowest corner of the lowest piece that no ball holds, else that piece's
// centroid; for an edge the first point past the covered run). Escape carving tests the pose
// there and, if it is in collision, adds its certified ball. `found` is false when nothing
// is left free.
struct CoverPoint {
  std::array<double, 3> lifted{};
  bool found = false;
};

// A test that may certify a whole sub-simplex (edge segment or sub-triangle) of the simplex
// as lying in the collision space, from its corners (escape carving's, built on
// common/collision/simplex_certificate.h). A certified piece holds no free pose and is dropped
// like one inside a ball. Corners are points of the simplex in its lifted frame, as the bound
// computes them; position_error bounds their distance from the true corners.
class CoverCertifier {
 public:
  virtual ~CoverCertifier() = default;
  // Evaluate a corner once; the handle names it in certifies() and free() for as long as the
  // certifier's owner keeps it (escape carving: while it carves one simplex).
  virtual int32_t evaluate(const std::array<double, 3>& lifted) = 0;
  // True only if every point of the simplex with these corners is in the collision space.
  virtual bool certifies(const int32_t* handles, const std::array<double, 3>* corners, int n,
                         double position_error) = 0;
  // The corner is a collision-free pose. Only a hint: the bounds stop once they reach the
  // potential of a free corner (the free part's minimum is no higher), which is sound at any
  // stopping point.
  virtual bool free(int32_t handle) const = 0;
};

// lifted[k]: vertex k's lifted position (period shift applied); potential[k] = P(vertex k);
// gradient_norm = |g|. Returns a value <= the minimum of P over the triangle minus the balls,
// and never below min_k potential[k] by more than the rounding margin (callers take the max
// with their other bounds).
//
// known: a lower bound the caller has already and takes the max with (make_filtration: the
// ball-aware bound). Where the search cannot end above it, it is skipped (the plain bound,
// min_k potential[k] less the margin, is returned: below known, so the caller's max is what
// the whole search would have given, bit for bit). It cannot when, on one of the triangle's
// edges, the piece at the subdivision's depth limit whose edge holds the last corner at or
// below known, and every piece that holds that one, has two corners on the edge that no one
// ball holds: none of them is ever dropped, so one of them is always in the search's heap,
// with a lowest corner at or below known (up to rounding, which the margin covers). That is
// up to 2 (depth + 1) corners against the balls, instead of the search's dozens; three in
// four of the triangles make_filtration tries end so. Only without an argmin or a certifier
// (escape carving's searches run whole).
double covered_triangle_bound(const std::array<double, 3>* lifted, const double* potential,
                              const CoverBalls& balls, double gradient_norm, double stop_at,
                              const TriangleCoverBudget& budget = {}, CoverPoint* argmin = nullptr,
                              CoverCertifier* certifier = nullptr,
                              double known = -std::numeric_limits<double>::infinity());

// The same for the edge lifted[0] -> lifted[1].
double covered_edge_bound(const std::array<double, 3>* lifted, const double* potential,
                          const CoverBalls& balls, double gradient_norm,
                          CoverPoint* argmin = nullptr, CoverCertifier* certifier = nullptr);

}  // namespace ebcs
