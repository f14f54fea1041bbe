#pragma once
// Internal to common/collision (and its tests): the pair-depth backends behind
// make_depth_backend(), and the exact depth with its minimising direction.
#include <memory>
#include <vector>

#include "common/collision/collision_checker.h"

namespace ebcs {

// Translational penetration depth of two convex CCW polygons given as vertex arrays: the
// minimum over the unit edge normals n of both polygons of the overlap along n,
// min(max_A n - min_B n, max_B n - min_A n). Returns 0 if some normal separates them (weakly).
// If `direction` is non-null and the depth is positive, it receives the unit vector along which
// translating b by the depth makes the pair touch (b + depth * direction is weakly separated).
// Allocation-free; floating point (relative rounding error of a few ulps of the coordinates).
double exact_penetration_depth(const Vec2* a, size_t na, const Vec2* b, size_t nb,
                               Vec2* direction = nullptr);
inline double exact_penetration_depth(const ConvexPiece& a, const ConvexPiece& b,
                                      Vec2* direction = nullptr) {
  return exact_penetration_depth(a.vertices.data(), a.vertices.size(), b.vertices.data(),
                                 b.vertices.size(), direction);
}

// The two evaluations behind exact_penetration_depth (depth_exact.cpp): every vertex on every
// normal, O(na nb), used when both have at most 64 vertices; rotating calipers, O(na + nb).
double exact_penetration_depth_quadratic(const Vec2* a, size_t na, const Vec2* b, size_t nb,
                                         Vec2* direction = nullptr);
double exact_penetration_depth_linear(const Vec2* a, size_t na, const Vec2* b, size_t nb,
                                      Vec2* direction = nullptr);

// Indices (increasing, so in ring order) of at most k of the vertices of the convex CCW ring
// v whose hull keeps much of its area (greedy, inscribed.cpp); all indices if v has <= k.
// Their hull is inscribed in v's, so any depth computed on it is at most v's.
std::vector<size_t> inscribed_vertex_subset(const std::vector<Vec2>& v, size_t k);
// A convex CCW ring, one corner per subset vertex, whose edges are parallel to the subset's
// chords and lie `margin` beyond v's supporting lines: it contains v with every vertex of v
// at least margin / 2 inside each edge (checked after construction). Empty if that check
// fails or the corners are ill-conditioned (then callers use v itself).
std::vector<Vec2> circumscribed_polygon(const std::vector<Vec2>& v,
                                        const std::vector<size_t>& subset, double margin);

std::unique_ptr<PairDepthBackend> make_exact_depth_backend();
std::unique_ptr<PairDepthBackend> make_ccd_depth_backend();

}  // namespace ebcs
