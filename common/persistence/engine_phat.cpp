// The reference H2 engine: the full boundary matrix in filtration order, the outside 3-cell
// last, reduced by PHAT's twist algorithm. Pairs only (no VoidStructure).
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunknown-pragmas"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <phat/boundary_matrix.h>
#include <phat/compute_persistence_pairs.h>
#include <phat/persistence_pairs.h>
#include <phat/representations/default_representations.h>
#pragma GCC diagnostic pop

#include "common/persistence/persistence.h"

namespace ebcs {

namespace {

}  // namespace

std::vector<PersistencePair> phat_pairs(const Complex& complex, const Filtration& filtration) {
  const size_t counts[4] = {complex.num_vertices(), complex.num_edges(), complex.num_triangles(),
                            complex.num_tetrahedra()};
  for (int d = 0; d < 4; ++d)
    if (filtration.value[d].size() != counts[d])
      throw std::invalid_argument("phat engine: filtration does not match the complex");
  if (complex.triangle_edges.size() != counts[2] ||
      complex.tetrahedron_triangles.size() != counts[3] ||
      complex.triangle_cofaces.size() != counts[2])
    throw std::invalid_argument("phat engine: boundary relations have the wrong size");
  const FiltrationPositions pos = filtration_positions(filtration);
  const std::vector<int64_t>& order = filtration.order;
  const phat::index n = phat::index(order.size());
  const phat::index outside_col = n;

  auto face_position = [&](int dim, int64_t index) -> phat::index {
    if (index < 0 || size_t(index) >= counts[dim])
      throw std::invalid_argument("phat engine: boundary face out of range");
    return phat::index(pos[size_t(dim)][size_t(index)]);
  };

  phat::boundary_matrix<phat::vector_vector> matrix;
  matrix.set_num_cols(n + 1);
  std::vector<phat::index> column;
  for (phat::index p = 0; p < n; ++p) {
    const int dim = SimplexId::dim(order[size_t(p)]);
    const size_t i = size_t(SimplexId::index(order[size_t(p)]));
    column.clear();
    if (dim == 1) {
      for (const int32_t v : complex.edges[i]) column.push_back(face_position(0, v));
    } else if (dim == 2) {
      for (const int32_t e : complex.triangle_edges[i]) column.push_back(face_position(1, e));
    } else if (dim == 3) {
      for (const int32_t f : complex.tetrahedron_triangles[i])
        column.push_back(face_position(2, f));
    }
    std::sort(column.begin(), column.end());
    for (const phat::index q : column)
      if (q >= p)
        throw std::invalid_argument(
            "phat engine: a face does not precede its coface in the order");
    matrix.set_dim(p, phat::dimension(dim));
    matrix.set_col(p, column);
  }
  // The outside 3-cell: its boundary is every triangle that has it as a coface.
  column.clear();
  for (size_t f = 0; f < counts[2]; ++f) {
    const auto& c = complex.triangle_cofaces[f];
    if (c[0] == kOutside || c[1] == kOutside) column.push_back(phat::index(pos[2][f]));
  }
  std::sort(column.begin(), column.end());
  matrix.set_dim(outside_col, 3);
  matrix.set_col(outside_col, column);

  phat::persistence_pairs pairs;
  phat::compute_persistence_pairs<phat::twist_reduction>(pairs, matrix);

  PersistenceResult result;
  for (phat::index k = 0; k < pairs.get_num_pairs(); ++k) {
    const std::pair<phat::index, phat::index> bd = pairs.get_pair(k);
    if (bd.second == outside_col)
      throw std::logic_error(
          "phat engine: the outside cell was paired (the complex is not a valid 3-ball or solid "
          "torus)");
    const int64_t birth_id = order[size_t(bd.first)];
    const int64_t death_id = order[size_t(bd.second)];
    if (SimplexId::dim(birth_id) != 2 || SimplexId::dim(death_id) != 3) continue;
    PersistencePair pp;
    pp.birth_triangle = int32_t(SimplexId::index(birth_id));
    pp.death_tetrahedron = int32_t(SimplexId::index(death_id));
    pp.birth = filtration.value[2][size_t(pp.birth_triangle)];
    pp.death = filtration.value[3][size_t(pp.death_tetrahedron)];
    result.pairs.push_back(pp);
  }
  std::sort(result.pairs.begin(), result.pairs.end(),
            [](const PersistencePair& a, const PersistencePair& b) {
              return a.birth_triangle < b.birth_triangle;
            });
  return result.pairs;
}

}  // namespace ebcs
