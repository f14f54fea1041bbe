#include "common/persistence/filtration.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ebcs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_alpha_size(const std::vector<uint8_t>& flags, size_t count, const char* what) {
  if (flags.size() != count)
    throw std::invalid_argument(std::string("make_filtration: ") + what + " has " +
                                std::to_string(flags.size()) + " entries for " +
                                std::to_string(count) + " simplices");
}

// value[index] and rank[index] of the simplices of one dimension with K vertices each.
// rank 0 is +inf (in A); rank r >= 1 is the r-th largest distinct vertex potential.
template <size_t K>
void fill_dimension(const std::vector<std::array<int32_t, K>>& simplices,
                    const std::vector<uint8_t>& in_alpha, const std::vector<double>& potential,
                    const std::vector<int32_t>& vertex_rank, std::vector<double>& value,
                    std::vector<int32_t>& rank) {
  const size_t n = simplices.size();
  const int64_t num_vertices = int64_t(potential.size());
  value.resize(n);
  rank.resize(n);
  std::atomic<bool> bad_vertex{false};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      if (in_alpha[i]) {
        value[i] = kInf;
        rank[i] = 0;
        continue;
      }
      double v = kInf;
      int32_t rk = 0;
      for (size_t k = 0; k < K; ++k) {
        const int32_t u = simplices[i][k];
        if (u < 0 || u >= num_vertices) {
          bad_vertex = true;
          break;
        }
        v = std::min(v, potential[u]);
        rk = std::max(rk, vertex_rank[u]);
      }
      value[i] = v;
      rank[i] = rk;
    }
  });
  if (bad_vertex) throw std::invalid_argument("make_filtration: simplex with a vertex index out of range");
}

}  // namespace

std::array<double, 2> potential_gradient(double angle_deg, double force) {
  if (!std::isfinite(angle_deg) || !std::isfinite(force))
    throw std::invalid_argument("potential_gradient: angle and force must be finite");
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0) a += 360.0;
  double c, s;
  if (a == 0) {
    c = 1, s = 0;
  } else if (a == 90) {
    c = 0, s = 1;
  } else if (a == 180) {
    c = -1, s = 0;
  } else if (a == 270) {
    c = 0, s = -1;
  } else {
    const double rad = a * (3.14159265358979323846 / 180.0);
    c = std::cos(rad);
    s = std::sin(rad);
  }
  return {force * c, force * s};
}

Filtration make_filtration(const Complex& complex, double angle_deg, double force) {
  const std::array<double, 2> g = potential_gradient(angle_deg, force);
  const size_t nv = complex.num_vertices();
  check_alpha_size(complex.vertex_in_alpha, nv, "vertex_in_alpha");
  check_alpha_size(complex.edge_in_alpha, complex.num_edges(), "edge_in_alpha");
  check_alpha_size(complex.triangle_in_alpha, complex.num_triangles(), "triangle_in_alpha");
  check_alpha_size(complex.tetrahedron_in_alpha, complex.num_tetrahedra(), "tetrahedron_in_alpha");
  if (nv >= size_t(std::numeric_limits<int32_t>::max()))
    throw std::invalid_argument("make_filtration: too many vertices");

  Filtration f;
  f.angle_deg = angle_deg;
  f.force = force;

  // Vertex potentials and their ranks among the distinct values (largest first, from 1).
  std::vector<double> potential(nv);
  tbb::parallel_for(size_t(0), nv, [&](size_t v) {
    potential[v] = g[0] * complex.vertex_position[v][0] + g[1] * complex.vertex_position[v][1];
  });
  for (size_t v = 0; v < nv; ++v)
    if (!std::isfinite(potential[v]))
      throw std::invalid_argument("make_filtration: non-finite potential at vertex " + std::to_string(v));
  std::vector<double> distinct(potential);
  std::sort(distinct.begin(), distinct.end(), std::greater<double>());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<int32_t> vertex_rank(nv);
  tbb::parallel_for(size_t(0), nv, [&](size_t v) {
    const auto it = std::lower_bound(distinct.begin(), distinct.end(), potential[v], std::greater<double>());
    vertex_rank[v] = int32_t(it - distinct.begin()) + 1;
  });
  const size_t num_ranks = distinct.size() + 1;

  // Values and ranks per dimension.
  std::array<std::vector<int32_t>, 4> rank;
  f.value[0].resize(nv);
  rank[0].resize(nv);
  tbb::parallel_for(size_t(0), nv, [&](size_t v) {
    const bool a = complex.vertex_in_alpha[v];
    f.value[0][v] = a ? kInf : potential[v];
    rank[0][v] = a ? 0 : vertex_rank[v];
  });
  fill_dimension(complex.edges, complex.edge_in_alpha, potential, vertex_rank, f.value[1], rank[1]);
  fill_dimension(complex.triangles, complex.triangle_in_alpha, potential, vertex_rank, f.value[2], rank[2]);
  fill_dimension(complex.tetrahedra, complex.tetrahedron_in_alpha, potential, vertex_rank, f.value[3], rank[3]);

  // Counting sort on bucket (rank, dim); scanning each dimension by increasing index keeps
  // the sort stable, which gives the index tie-break. Sequential, hence thread-independent.
  std::vector<int64_t> cursor(num_ranks * 4 + 1, 0);
  for (int d = 0; d < 4; ++d)
    for (const int32_t r : rank[d]) ++cursor[size_t(r) * 4 + size_t(d) + 1];
  for (size_t b = 1; b < cursor.size(); ++b) cursor[b] += cursor[b - 1];
  f.order.resize(size_t(cursor.back()));
  for (int d = 0; d < 4; ++d) {
    const std::vector<int32_t>& rd = rank[d];
    for (size_t i = 0; i < rd.size(); ++i)
      f.order[size_t(cursor[size_t(rd[i]) * 4 + size_t(d)]++)] = SimplexId::make(d, int64_t(i));
  }
  return f;
}

FiltrationPositions filtration_positions(const Filtration& filtration) {
  FiltrationPositions pos;
  size_t total = 0;
  for (int d = 0; d < 4; ++d) {
    pos[d].assign(filtration.value[d].size(), -1);
    total += pos[d].size();
  }
  const std::vector<int64_t>& order = filtration.order;
  if (order.size() != total)
    throw std::invalid_argument("filtration_positions: order has " + std::to_string(order.size()) +
                                " entries for " + std::to_string(total) + " simplices");
  std::atomic<bool> bad{false};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, order.size(), 1 << 14),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t p = r.begin(); p != r.end(); ++p) {
                        const int d = SimplexId::dim(order[p]);
                        const int64_t i = SimplexId::index(order[p]);
                        if (d < 0 || d > 3 || i >= int64_t(pos[d].size())) {
                          bad = true;
                          continue;
                        }
                        pos[d][size_t(i)] = int64_t(p);
                      }
                    });
  if (bad) throw std::invalid_argument("filtration_positions: order holds a simplex out of range");
  for (int d = 0; d < 4; ++d)
    for (const int64_t p : pos[d])
      if (p < 0) throw std::invalid_argument("filtration_positions: order misses a simplex");
  return pos;
}

}  // namespace ebcs
