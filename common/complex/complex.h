#pragma once
// The lifted, periodic complex: a triangulation of the sampled region of R^2 x S^1 (a solid
// torus) plus one extra 3-cell, "outside", standing for everything beyond the convex hull of
// the lifted samples. Every triangle has exactly two cofaces (tetrahedra or outside).
//
// Simplices are stored per dimension in a canonical order (sorted vertex tuples), so files
// never depend on thread count or insertion order. A simplex of the periodic complex is a
// set of vertices together with the period shift of each: `*_shift` holds, per vertex of the
// simplex, how many periods (theta += 2 pi) to add to that vertex's stored position to get
// the simplex's geometric representative; the first vertex always has shift 0.
#include <array>
#include <cstdint>
#include <vector>

namespace ebcs {

constexpr int32_t kOutside = -1;  // the outside 3-cell, in triangle_cofaces

struct Complex {
  double theta_scale = 1;  // lifted z = theta_scale * theta
  double period = 0;       // 2 pi * theta_scale

  // Vertices: lifted position (x, y, z in [0, period)), sample index, ball radius.
  std::vector<std::array<double, 3>> vertex_position;
  std::vector<double> vertex_radius;
  std::vector<int64_t> vertex_sample;

  std::vector<std::array<int32_t, 2>> edges;
  std::vector<std::array<int8_t, 2>> edge_shift;
  std::vector<std::array<int32_t, 3>> triangles;
  std::vector<std::array<int8_t, 3>> triangle_shift;
  std::vector<std::array<int32_t, 4>> tetrahedra;
  std::vector<std::array<int8_t, 4>> tetrahedron_shift;

  // Boundary relations (indices into the next lower dimension).
  std::vector<std::array<int32_t, 3>> triangle_edges;
  std::vector<std::array<int32_t, 4>> tetrahedron_triangles;
  // The two 3-cells each triangle separates (tetrahedron index or kOutside), smaller first
  // with kOutside first when present.
  std::vector<std::array<int32_t, 2>> triangle_cofaces;

  // Membership in the weighted alpha complex A at alpha = 0 (1 = in A).
  std::vector<uint8_t> vertex_in_alpha, edge_in_alpha, triangle_in_alpha, tetrahedron_in_alpha;

  size_t num_vertices() const { return vertex_position.size(); }
  size_t num_edges() const { return edges.size(); }
  size_t num_triangles() const { return triangles.size(); }
  size_t num_tetrahedra() const { return tetrahedra.size(); }
  // V - E + F - T of the finite complex: 0 for a solid torus.
  int64_t euler_characteristic() const {
    return int64_t(num_vertices()) - int64_t(num_edges()) + int64_t(num_triangles()) -
           int64_t(num_tetrahedra());
  }
};

}  // namespace ebcs
