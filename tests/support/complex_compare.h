#pragma once
// One comparison of two complexes for the tests: every array equal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/complex/complex.h"

namespace ebcs::test {

struct SameComplexOptions {
  bool sample_index = true;       // compare vertex_sample (not after a permutation)
  double position_tolerance = 0;  // vertex positions (a whole-turn shift rounds z)
};

// Expects a and b to be the same complex; returns the number of simplices in A (of a), so a
// caller can check the comparison was not vacuous. Flag arrays report how many entries
// differ and the first.
inline size_t expect_same_complex(const Complex& a, const Complex& b,
                                  const SameComplexOptions& o = {}) {
  EXPECT_EQ(a.theta_scale, b.theta_scale);
  EXPECT_EQ(a.period, b.period);
  EXPECT_EQ(a.num_vertices(), b.num_vertices());
  if (a.num_vertices() == b.num_vertices()) {
    size_t far = 0;
    for (size_t i = 0; i < a.num_vertices(); ++i)
      for (int k = 0; k < 3; ++k)
        far +=
            !(std::abs(a.vertex_position[i][k] - b.vertex_position[i][k]) <= o.position_tolerance);
    EXPECT_EQ(far, 0u) << "vertex positions differ beyond " << o.position_tolerance;
  }
  EXPECT_TRUE(a.vertex_radius == b.vertex_radius) << "vertex_radius";
  if (o.sample_index) {
    EXPECT_TRUE(a.vertex_sample == b.vertex_sample) << "vertex_sample";
  }
  EXPECT_TRUE(a.edges == b.edges) << "edges";
  EXPECT_TRUE(a.edge_shift == b.edge_shift) << "edge_shift";
  EXPECT_TRUE(a.triangles == b.triangles) << "triangles";
  EXPECT_TRUE(a.triangle_shift == b.triangle_shift) << "triangle_shift";
  EXPECT_TRUE(a.tetrahedra == b.tetrahedra) << "tetrahedra";
  EXPECT_TRUE(a.tetrahedron_shift == b.tetrahedron_shift) << "tetrahedron_shift";
  EXPECT_TRUE(a.triangle_edges == b.triangle_edges) << "triangle_edges";
  EXPECT_TRUE(a.tetrahedron_triangles == b.tetrahedron_triangles) << "tetrahedron_triangles";
  EXPECT_TRUE(a.triangle_cofaces == b.triangle_cofaces) << "triangle_cofaces";
  const auto same = [](const std::vector<uint8_t>& u, const std::vector<uint8_t>& v,
                       const char* what) {
    EXPECT_EQ(u.size(), v.size()) << what;
    size_t differ = 0, first = u.size();
    for (size_t i = 0; i < std::min(u.size(), v.size()); ++i)
      if (u[i] != v[i]) first = std::min(first, i), ++differ;
    EXPECT_EQ(differ, 0u) << what << ": first difference at " << first;
    size_t in = 0;
    for (uint8_t f : u) in += f != 0;
    return in;
  };
  return same(a.vertex_in_alpha, b.vertex_in_alpha, "vertex_in_alpha") +
         same(a.edge_in_alpha, b.edge_in_alpha, "edge_in_alpha") +
         same(a.triangle_in_alpha, b.triangle_in_alpha, "triangle_in_alpha") +
         same(a.tetrahedron_in_alpha, b.tetrahedron_in_alpha, "tetrahedron_in_alpha");
}

}  // namespace ebcs::test
