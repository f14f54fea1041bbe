#pragma once
// One comparison of the per-sample arrays of two sample sets, for the tests.
#include <gtest/gtest.h>

#include "common/io/samples_file.h"

namespace ebcs::test {

inline void expect_same_sample_arrays(const SampleSet& a, const SampleSet& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.attempt, b.attempt);
}

}  // namespace ebcs::test
