#pragma once
// A certified lower bound of the potential over the free part of one triangle: the triangle
// minus the (closed) balls of its three vertices. Used by FiltrationValues::kCoveredTriangles.
//
// Why triangles: a free path from a void to the outside crosses tetrahedra through
// triangles, and a tetrahedron's value is never above its faces', so the escape level of a
// cage is the value of some triangle (or its edges). The cone bound of ball_aware_simplex_bound
// only uses the lowest vertex's ball; at a narrow passage the free part of a triangle is the
// small gap that the three balls leave in its middle, far above that bound.
//
// Method (branch and bound, exact in its tiling): the triangle is split into four by its edge
// midpoints, recursively, in barycentric coordinates that are dyadic and therefore exact in
// double, so the sub-triangles tile the triangle exactly. A sub-triangle whose three corners
// lie in one ball lies in it (a ball is convex): it holds no free pose and is dropped. The
// potential is linear, so over a sub-triangle it is at least its lowest corner's. The lowest
// sub-triangle that is not dropped is split next (best first); the bound is the lowest
// corner value of the lowest sub-triangle left when that one is `max_depth` splits deep, the
// work budget is spent, or it reaches `stop_at` (no higher bound is needed). If every
// sub-triangle is dropped the triangle holds no free pose; the bound is then its highest
// vertex potential (any value would be sound; this one keeps the filtration finite).
//
// Rounding: a corner counts as inside a ball only when its computed distance is below the
// radius by a margin that covers the error of the computed corner and centre (each lifted
// coordinate rounded a few times at magnitude M: 64 eps M in all, far above it) plus 1e-12 of
// the radius for the distance itself; so the true corner is in the true closed ball. The
// corner potentials are interpolated from the vertex potentials as computed (as every value
// rule takes them), and the result is lowered by 32 eps + 1e-12 of their magnitude for the
// interpolation's rounding (a few eps of it), and by 4 eps |g| M like
// ball_aware_simplex_bound; no absolute term, so a scene scaled by k gets k times the bound.
#include <array>
#include <cstddef>

namespace ebcs {

struct TriangleCoverBudget {
  int max_depth = 7;            // splits; the sub-triangles' edges are 1/128 of the triangle's
  size_t max_splits = 2000;     // sub-triangles split before the bound is taken as it stands
};

// lifted[k]: vertex k's lifted position (period shift applied); potential[k] = P(vertex k);
// radius[k]: its ball radius (0 if free); gradient_norm = |g|. Returns a value <= the minimum
// of P over the triangle minus the three closed balls, and never below min_k potential[k] by
// more than the rounding margin (callers take the max with their other bounds).
double covered_triangle_bound(const std::array<double, 3>* lifted, const double* potential,
                              const double* radius, double gradient_norm, double stop_at,
                              const TriangleCoverBudget& budget = {});

}  // namespace ebcs
