#pragma once
// The collision tests of a complex's tetrahedron centroids, made once and shared: by escape
// carving's search for its best cages and by the cages that follow it, and by every direction
// of the complex (docs/design.md, "One complex, many directions"). A void's lowest free pose is
// searched from its tetrahedra's centroids (common/cages/cages.h), and most voids, with most
// of their tetrahedra, are the same in every direction: pockets of the collision space whose
// centroids are all in collision. Those tests were most of the cages' time per direction.
//
// Each entry is the checker's answer for one fixed pose (the centroid as
// tetrahedron_centroid_pose computes it), so a result does not depend on which direction or
// thread asked first: sharing changes times only. Thread-safe; entries are relaxed atomics
// (a race tests a pose twice and stores the same answer).
#include <atomic>
#include <cstdint>
#include <memory>

#include "common/collision/collision_checker.h"
#include "common/complex/complex.h"

namespace ebcs {

class CentroidTests {
 public:
  // For the tetrahedra of `complex` with `checker` (the scene's; one checker's answers only).
  CentroidTests(const Complex& complex, const CollisionChecker& checker);
  // Whether tetrahedron t's centroid pose `q` (tetrahedron_centroid_pose(complex, t)) is in
  // collision. t must be a tetrahedron of the complex.
  bool in_collision(int32_t t, const Pose& q) const;
  // The checker's tests made so far (a race may make one twice).
  int64_t tests() const { return tests_.load(std::memory_order_relaxed); }

 private:
  const CollisionChecker& checker_;
  size_t size_;
  mutable std::atomic<int64_t> tests_{0};
  // 0: not tested yet, 1: free, 2: in collision.
  std::unique_ptr<std::atomic<uint8_t>[]> state_;
};

}  // namespace ebcs
