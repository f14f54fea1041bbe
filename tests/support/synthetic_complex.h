#pragma once
// Synthetic complexes for the persistence tests and benchmarks (header-only, so that tests
// need nothing beyond test_support.cpp): the Delaunay triangulation of 3-D points as a
// Complex of a 3-ball (all period shifts 0, infinite cells -> kOutside), canonical sorted
// simplices and boundary relations, plus ways to choose an alpha subcomplex closed under faces.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common/complex/complex.h"

namespace ebcs::test {

using Point3 = std::array<double, 3>;

namespace synthetic_detail {

template <size_t K>
int32_t find_simplex(const std::vector<std::array<int32_t, K>>& sorted,
                     const std::array<int32_t, K>& s) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), s);
  if (it == sorted.end() || *it != s) throw std::logic_error("synthetic complex: missing face");
  return int32_t(it - sorted.begin());
}

}  // namespace synthetic_detail

// The Delaunay triangulation of `points` (not all coplanar) as a Complex: vertex i is
// points[i]; simplices sorted lexicographically by their sorted vertex tuples; nothing in A.
inline Complex complex_from_points(const std::vector<Point3>& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<int32_t, K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb>;
  using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
  using synthetic_detail::find_simplex;

  std::vector<std::pair<K::Point_3, int32_t>> input;
  input.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    input.emplace_back(K::Point_3(points[i][0], points[i][1], points[i][2]), int32_t(i));
  Delaunay dt(input.begin(), input.end());
  if (dt.dimension() != 3)
    throw std::invalid_argument("complex_from_points: points are degenerate");
  if (dt.number_of_vertices() != points.size())
    throw std::invalid_argument("complex_from_points: duplicate points");

  Complex c;
  c.vertex_position = points;
  c.vertex_radius.assign(points.size(), 0.0);
  c.vertex_sample.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) c.vertex_sample[i] = int64_t(i);

  for (auto cell = dt.finite_cells_begin(); cell != dt.finite_cells_end(); ++cell) {
    std::array<int32_t, 4> t;
    for (int k = 0; k < 4; ++k) t[size_t(k)] = cell->vertex(k)->info();
    std::sort(t.begin(), t.end());
    c.tetrahedra.push_back(t);
  }
  std::sort(c.tetrahedra.begin(), c.tetrahedra.end());

  // Triangles with the tetrahedra they bound.
  std::vector<std::pair<std::array<int32_t, 3>, int32_t>> incidences;
  incidences.reserve(c.tetrahedra.size() * 4);
  for (size_t t = 0; t < c.tetrahedra.size(); ++t) {
    const auto& v = c.tetrahedra[t];
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int32_t, 3> f;
      int n = 0;
      for (int k = 0; k < 4; ++k)
        if (k != skip) f[size_t(n++)] = v[size_t(k)];
      incidences.emplace_back(f, int32_t(t));
    }
  }
  std::sort(incidences.begin(), incidences.end());
  for (size_t i = 0; i < incidences.size();) {
    size_t j = i + 1;
    while (j < incidences.size() && incidences[j].first == incidences[i].first) ++j;
    if (j - i > 2) throw std::logic_error("synthetic complex: triangle with more than two cofaces");
    c.triangles.push_back(incidences[i].first);
    if (j - i == 2)
      c.triangle_cofaces.push_back({incidences[i].second, incidences[i + 1].second});
    else
      c.triangle_cofaces.push_back({kOutside, incidences[i].second});
    i = j;
  }

  for (const auto& f : c.triangles) {
    c.edges.push_back({f[0], f[1]});
    c.edges.push_back({f[0], f[2]});
    c.edges.push_back({f[1], f[2]});
  }
  std::sort(c.edges.begin(), c.edges.end());
  c.edges.erase(std::unique(c.edges.begin(), c.edges.end()), c.edges.end());

  c.triangle_edges.resize(c.triangles.size());
  for (size_t i = 0; i < c.triangles.size(); ++i) {
    const auto& f = c.triangles[i];
    c.triangle_edges[i] = {find_simplex(c.edges, {f[0], f[1]}), find_simplex(c.edges, {f[0], f[2]}),
                           find_simplex(c.edges, {f[1], f[2]})};
  }
  c.tetrahedron_triangles.resize(c.tetrahedra.size());
  for (size_t i = 0; i < c.tetrahedra.size(); ++i) {
    const auto& v = c.tetrahedra[i];
    c.tetrahedron_triangles[i] = {find_simplex(c.triangles, {v[1], v[2], v[3]}),
                                  find_simplex(c.triangles, {v[0], v[2], v[3]}),
                                  find_simplex(c.triangles, {v[0], v[1], v[3]}),
                                  find_simplex(c.triangles, {v[0], v[1], v[2]})};
  }

  c.edge_shift.assign(c.edges.size(), {0, 0});
  c.triangle_shift.assign(c.triangles.size(), {0, 0, 0});
  c.tetrahedron_shift.assign(c.tetrahedra.size(), {0, 0, 0, 0});
  c.vertex_in_alpha.assign(c.num_vertices(), 0);
  c.edge_in_alpha.assign(c.num_edges(), 0);
  c.triangle_in_alpha.assign(c.num_triangles(), 0);
  c.tetrahedron_in_alpha.assign(c.num_tetrahedra(), 0);
  return c;
}

// n points uniform in [0, side)^3.
inline std::vector<Point3> random_points(size_t n, uint64_t seed, double side = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Point3> p(n);
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  return p;
}

// The grid {0..n-1}^3 * spacing; point (i, j, k) has index (i * n + j) * n + k, with x = i,
// y = j, z = k. Unjittered grids are degenerate for Delaunay; CGAL resolves that exactly and
// every tetrahedron then lies in one grid cube.
inline std::vector<Point3> grid_points(int n, double spacing = 1.0) {
  std::vector<Point3> p;
  p.reserve(size_t(n) * size_t(n) * size_t(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.push_back({i * spacing, j * spacing, k * spacing});
  return p;
}

// A = the full subcomplex on the marked vertices: every simplex whose vertices are all marked.
inline void set_alpha_full_subcomplex(Complex& c, const std::vector<uint8_t>& marked) {
  c.vertex_in_alpha = marked;
  for (size_t i = 0; i < c.num_edges(); ++i)
    c.edge_in_alpha[i] = marked[size_t(c.edges[i][0])] && marked[size_t(c.edges[i][1])];
  for (size_t i = 0; i < c.num_triangles(); ++i) {
    const auto& f = c.triangles[i];
    c.triangle_in_alpha[i] = marked[size_t(f[0])] && marked[size_t(f[1])] && marked[size_t(f[2])];
  }
  for (size_t i = 0; i < c.num_tetrahedra(); ++i) {
    const auto& t = c.tetrahedra[i];
    c.tetrahedron_in_alpha[i] = marked[size_t(t[0])] && marked[size_t(t[1])] &&
                                marked[size_t(t[2])] && marked[size_t(t[3])];
  }
}

// A = the closure of randomly chosen simplices (probability p[dim] each): a subcomplex that is
// in general not a full subcomplex (edges whose vertices are in A need not be).
inline void set_alpha_random_closure(Complex& c, uint64_t seed, std::array<double, 4> p) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t i = 0; i < c.num_tetrahedra(); ++i) c.tetrahedron_in_alpha[i] = u(rng) < p[3];
  for (size_t i = 0; i < c.num_triangles(); ++i) c.triangle_in_alpha[i] = u(rng) < p[2];
  for (size_t i = 0; i < c.num_edges(); ++i) c.edge_in_alpha[i] = u(rng) < p[1];
  for (size_t i = 0; i < c.num_vertices(); ++i) c.vertex_in_alpha[i] = u(rng) < p[0];
  for (size_t i = 0; i < c.num_tetrahedra(); ++i)
    if (c.tetrahedron_in_alpha[i])
      for (const int32_t f : c.tetrahedron_triangles[i]) c.triangle_in_alpha[size_t(f)] = 1;
  for (size_t i = 0; i < c.num_triangles(); ++i)
    if (c.triangle_in_alpha[i])
      for (const int32_t e : c.triangle_edges[i]) c.edge_in_alpha[size_t(e)] = 1;
  for (size_t i = 0; i < c.num_edges(); ++i)
    if (c.edge_in_alpha[i])
      for (const int32_t v : c.edges[i]) c.vertex_in_alpha[size_t(v)] = 1;
}

// Whether A is closed under faces.
inline bool alpha_is_closed(const Complex& c) {
  for (size_t i = 0; i < c.num_tetrahedra(); ++i)
    if (c.tetrahedron_in_alpha[i])
      for (const int32_t f : c.tetrahedron_triangles[i])
        if (!c.triangle_in_alpha[size_t(f)]) return false;
  for (size_t i = 0; i < c.num_triangles(); ++i)
    if (c.triangle_in_alpha[i])
      for (const int32_t e : c.triangle_edges[i])
        if (!c.edge_in_alpha[size_t(e)]) return false;
  for (size_t i = 0; i < c.num_edges(); ++i)
    if (c.edge_in_alpha[i])
      for (const int32_t v : c.edges[i])
        if (!c.vertex_in_alpha[size_t(v)]) return false;
  return true;
}

// A Delaunay complex of n points in [0,1) x [0,1) x [0, 3) stored the periodic way: period 1,
// stored z = z - floor(z), and per simplex the shifts that bring its vertices back together
// (shift_k = floor(z_k) - floor(z_0)), so geometry is only right when shifts are applied.
// Radii uniform in [0, max_radius] (a quarter of them 0), a few frame vertices (radius 0,
// sample -1), and A the closure of random simplices with many vertices in A.
inline Complex shifted_complex(size_t n, uint64_t seed, double max_radius, double vertex_alpha = 0.6) {
  std::vector<Point3> pts = random_points(n, seed);
  for (auto& p : pts) p[2] *= 3.0;
  Complex c = complex_from_points(pts);
  c.theta_scale = 1.0 / (2 * 3.14159265358979323846);
  c.period = 1.0;
  std::vector<int> floor_z(n);
  for (size_t v = 0; v < n; ++v) {
    floor_z[v] = int(std::floor(pts[v][2]));
    c.vertex_position[v][2] = pts[v][2] - floor_z[v];
  }
  auto shifts = [&](const auto& simplices, auto& shift) {
    for (size_t i = 0; i < simplices.size(); ++i)
      for (size_t k = 0; k < simplices[i].size(); ++k)
        shift[i][k] = int8_t(floor_z[size_t(simplices[i][k])] - floor_z[size_t(simplices[i][0])]);
  };
  shifts(c.edges, c.edge_shift);
  shifts(c.triangles, c.triangle_shift);
  shifts(c.tetrahedra, c.tetrahedron_shift);
  std::mt19937_64 rng(seed * 7 + 3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t v = 0; v < n; ++v) {
    const double x = u(rng);
    if (x < 0.05) {
      c.vertex_sample[v] = -1;
      c.vertex_radius[v] = 0;
    } else {
      c.vertex_radius[v] = x < 0.25 ? 0.0 : max_radius * u(rng);
    }
  }
  set_alpha_random_closure(c, seed + 11, {vertex_alpha, 0.02, 0.02, 0.02});
  return c;
}

// Rounds x and y of every vertex to `levels` values over [lo, hi] (after triangulating): the
// combinatorics stay, the potentials tie massively.
inline void quantize_xy(Complex& c, int levels, double lo = 0.0, double hi = 1.0) {
  const double step = (hi - lo) / std::max(levels - 1, 1);
  for (auto& p : c.vertex_position)
    for (int k = 0; k < 2; ++k) p[size_t(k)] = lo + step * std::round((p[size_t(k)] - lo) / step);
}

}  // namespace ebcs::test
