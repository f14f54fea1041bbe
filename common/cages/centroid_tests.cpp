#include "common/cages/centroid_tests.h"

#include <stdexcept>

namespace ebcs {

CentroidTests::CentroidTests(const Complex& complex, const CollisionChecker& checker)
    : checker_(checker),
      size_(complex.num_tetrahedra()),
      state_(new std::atomic<uint8_t>[complex.num_tetrahedra()]()) {}

bool CentroidTests::in_collision(int32_t t, const Pose& q) const {
  if (t < 0 || size_t(t) >= size_)
    throw std::invalid_argument("CentroidTests: tetrahedron out of range");
  std::atomic<uint8_t>& s = state_[size_t(t)];
  const uint8_t known = s.load(std::memory_order_relaxed);
  if (known) return known == 2;
  const bool hit = checker_.in_collision(q);
  tests_.fetch_add(1, std::memory_order_relaxed);
  s.store(hit ? 2 : 1, std::memory_order_relaxed);
  return hit;
}

std::optional<CentroidTests::Segment> CentroidTests::segment(int32_t t, int k) const {
  if (t < 0 || size_t(t) >= size_ || k < 0 || k > 3)
    throw std::invalid_argument("CentroidTests: segment out of range");
  const auto it = segments_.find(4 * int64_t(t) + k);
  if (it == segments_.end()) return std::nullopt;
  return it->second;
}

void CentroidTests::keep_segment(int32_t t, int k, Segment s) const {
  if (t < 0 || size_t(t) >= size_ || k < 0 || k > 3 || s.last_free_1024 >= 1024)
    throw std::invalid_argument("CentroidTests: segment out of range");
  segments_.emplace(4 * int64_t(t) + k, s);
}

}  // namespace ebcs
