#pragma once
// Internal to common/collision (and its tests): the pair-depth backends behind
// make_depth_backend(), and the exact depth with its minimising direction.
#include <memory>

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

std::unique_ptr<PairDepthBackend> make_exact_depth_backend();
std::unique_ptr<PairDepthBackend> make_ccd_depth_backend();

}  // namespace ebcs
