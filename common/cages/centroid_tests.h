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
//
// From a free centroid, the search bisects the segment toward each vertex below it (11
// collision tests); which vertices those are depends on the direction, the tests themselves
// do not (fixed points of the segment), so their outcome is kept here as well, for the
// segments searched (a table of those alone: a few thousand a direction).
#include <tbb/concurrent_unordered_map.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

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

  // The outcome of the bisection from tetrahedron t's centroid toward its vertex k
  // (common/cages/cages.cpp, lowest_free_pose): the last free fraction of the segment found,
  // in 1/1024ths (ten halvings: exact), and whether the pose backed off from there is free.
  struct Segment {
    uint16_t last_free_1024;
    bool back_off_free;
  };
  std::optional<Segment> segment(int32_t t, int k) const;
  // Keeps the outcome of that bisection (a race keeps the first of two equal ones).
  void keep_segment(int32_t t, int k, Segment s) const;

 private:
  const CollisionChecker& checker_;
  size_t size_;
  mutable std::atomic<int64_t> tests_{0};
  // 0: not tested yet, 1: free, 2: in collision.
  std::unique_ptr<std::atomic<uint8_t>[]> state_;
  // By 4 t + k.
  mutable tbb::concurrent_unordered_map<int64_t, Segment> segments_;
};

}  // namespace ebcs
