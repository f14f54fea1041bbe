#pragma once
// Betti numbers (over Z2) of a subcomplex of an ebcs::Complex, with PHAT: the reference for
// the triangulation tests. Header-only so any test can include it.
#include <phat/boundary_matrix.h>
#include <phat/compute_persistence_pairs.h>
#include <phat/persistence_pairs.h>
#include <phat/representations/default_representations.h>
#include <phat/algorithms/twist_reduction.h>

#include <algorithm>
#include <array>
#include <vector>

#include "common/complex/complex.h"

namespace ebcs::test {

// keep[dim][i]: whether simplex i of dimension dim belongs to the subcomplex (must be closed
// under faces). Returns b0..b3.
inline std::array<int64_t, 4> betti_numbers(const Complex& c,
                                            const std::array<std::vector<uint8_t>, 4>& keep) {
  std::array<std::vector<int64_t>, 4> id;
  int64_t next = 0;
  size_t counts[4] = {c.num_vertices(), c.num_edges(), c.num_triangles(), c.num_tetrahedra()};
  for (int d = 0; d < 4; ++d) {
    id[d].assign(counts[d], -1);
    for (size_t i = 0; i < counts[d]; ++i)
      if (keep[d][i]) id[d][i] = next++;
  }
  phat::boundary_matrix<phat::vector_vector> m;
  m.set_num_cols(next);
  std::vector<phat::index> col;
  auto set = [&](int d, size_t i, std::vector<phat::index> faces) {
    for (auto f : faces)
      if (f < 0) throw std::runtime_error("betti_numbers: subcomplex not closed under faces");
    std::sort(faces.begin(), faces.end());
    m.set_dim(id[d][i], d);
    m.set_col(id[d][i], faces);
  };
  for (size_t i = 0; i < counts[0]; ++i)
    if (id[0][i] >= 0) set(0, i, {});
  for (size_t i = 0; i < counts[1]; ++i)
    if (id[1][i] >= 0) set(1, i, {id[0][c.edges[i][0]], id[0][c.edges[i][1]]});
  for (size_t i = 0; i < counts[2]; ++i)
    if (id[2][i] >= 0)
      set(2, i,
          {id[1][c.triangle_edges[i][0]], id[1][c.triangle_edges[i][1]],
           id[1][c.triangle_edges[i][2]]});
  for (size_t i = 0; i < counts[3]; ++i)
    if (id[3][i] >= 0) {
      const auto& t = c.tetrahedron_triangles[i];
      set(3, i, {id[2][t[0]], id[2][t[1]], id[2][t[2]], id[2][t[3]]});
    }
  phat::persistence_pairs pairs;
  phat::compute_persistence_pairs<phat::twist_reduction>(pairs, m);
  std::vector<uint8_t> paired(next, 0);
  for (phat::index k = 0; k < pairs.get_num_pairs(); ++k) {
    paired[pairs.get_pair(k).first] = 1;
    paired[pairs.get_pair(k).second] = 1;
  }
  std::array<int64_t, 4> b = {0, 0, 0, 0};
  for (phat::index j = 0; j < next; ++j)
    if (!paired[j]) ++b[m.get_dim(j)];
  return b;
}

inline std::array<int64_t, 4> alpha_betti_numbers(const Complex& c) {
  return betti_numbers(
      c, {c.vertex_in_alpha, c.edge_in_alpha, c.triangle_in_alpha, c.tetrahedron_in_alpha});
}

}  // namespace ebcs::test
