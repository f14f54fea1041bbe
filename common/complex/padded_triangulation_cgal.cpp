#include "common/complex/padded_triangulation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Fixed_alpha_shape_3.h>
#include <CGAL/Fixed_alpha_shape_cell_base_3.h>
#include <CGAL/Fixed_alpha_shape_vertex_base_3.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/util/timer.h"

namespace ebcs {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Wp = K::Weighted_point_3;
using P3 = K::Point_3;

// Vertex info: index into the padded point array.
using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vbi = CGAL::Triangulation_vertex_base_with_info_3<int32_t, K, Vb0>;
using Vb = CGAL::Fixed_alpha_shape_vertex_base_3<K, Vbi>;
using Cb0 = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>,
                                                    CGAL::Discard_hidden_points>;
using Cb = CGAL::Fixed_alpha_shape_cell_base_3<K, Cb0>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Rt = CGAL::Regular_triangulation_3<K, Tds>;
using Alpha = CGAL::Fixed_alpha_shape_3<Rt>;

struct Copy {
  int32_t base;
  int8_t shift;
};

// Power centre and radius^2 of four weighted points, relative to the first (in doubles; the
// caller adds a safety margin).
bool orthosphere(const std::array<std::array<double, 3>, 4>& p, const std::array<double, 4>& w,
                 std::array<double, 3>& centre, double& radius2) {
  double a[3][3], b[3];
  for (int i = 0; i < 3; ++i) {
    double n2 = 0;
    for (int k = 0; k < 3; ++k) {
      a[i][k] = 2 * (p[i + 1][k] - p[0][k]);
      n2 += (p[i + 1][k] - p[0][k]) * (p[i + 1][k] - p[0][k]);
    }
    b[i] = n2 - w[i + 1] + w[0];
  }
  double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
               a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
               a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  if (!(std::abs(det) > 0)) return false;
  double u[3];
  for (int c = 0; c < 3; ++c) {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) m[i][k] = k == c ? b[i] : a[i][k];
    u[c] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
            m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
            m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) /
           det;
  }
  radius2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] - w[0];
  for (int k = 0; k < 3; ++k) centre[k] = p[0][k] + u[k];
  return std::isfinite(radius2);
}

}  // namespace

PaddedTriangulation triangulate_padded(const PaddedTriangulationInput& in) {
  const double L = in.period, pad = in.padding;
  const int32_t n = int32_t(in.position.size());
  const int kmax = int(std::ceil(pad / L)) + 1;

  std::vector<Copy> copies;
  std::vector<std::pair<Wp, int32_t>> points;
  copies.reserve(n + n / 2);
  points.reserve(n + n / 2);
  double wmax = 0;
  for (int32_t i = 0; i < n; ++i) wmax = std::max(wmax, in.weight[i]);
  for (int k = -kmax; k <= kmax; ++k) {
    for (int32_t i = 0; i < n; ++i) {
      const auto& p = in.position[i];
      double z = k == 0 ? p[2] : p[2] + k * L;
      if (k != 0 && !(z >= -pad && z < L + pad)) continue;
      points.emplace_back(Wp(P3(p[0], p[1], z), in.weight[i]), int32_t(copies.size()));
      copies.push_back({i, int8_t(k)});
    }
  }

  PaddedTriangulation out;
  out.points_inserted = int64_t(points.size());
  Timer t_insert;
  Rt rt;
  rt.insert(points.begin(), points.end());
  out.insert_seconds = t_insert.seconds();
  Timer t_alpha;
  Alpha alpha(rt, 0);  // takes over rt's content
  out.alpha_seconds = t_alpha.seconds();
  Timer t_extract;

  out.base_vertex_present.assign(n, 0);
  out.base_vertex_in_alpha.assign(n, 0);
  for (auto v = alpha.finite_vertices_begin(); v != alpha.finite_vertices_end(); ++v) {
    const Copy& c = copies[v->info()];
    if (c.shift != 0) continue;
    out.base_vertex_present[c.base] = 1;
    out.base_vertex_in_alpha[c.base] = alpha.classify(Rt::Vertex_handle(v)) != Alpha::EXTERIOR;
  }

  static const int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (auto c = alpha.all_cells_begin(); c != alpha.all_cells_end(); ++c) {
    const bool infinite = alpha.is_infinite(c);
    if (!infinite) ++out.finite_cells_total;
    // Local vertex order by (rank, shift); the infinite vertex sorts last.
    std::array<std::pair<int64_t, int>, 4> order;
    for (int j = 0; j < 4; ++j) {
      auto v = c->vertex(j);
      int64_t key = alpha.is_infinite(v) ? (int64_t(kInfiniteRank) << 8)
                                         : (int64_t(copies[v->info()].base) << 8) +
                                               (copies[v->info()].shift + 128);
      order[j] = {key, j};
    }
    std::sort(order.begin(), order.end());
    const Copy first = copies[c->vertex(order[0].second)->info()];
    if (first.shift != 0) continue;  // not owned by the base period
    RawCell rc;
    std::array<int, 4> local;  // position in rank order -> CGAL index
    bool degenerate = false;
    for (int j = 0; j < 4; ++j) {
      local[j] = order[j].second;
      auto v = c->vertex(local[j]);
      if (alpha.is_infinite(v)) {
        rc.rank[j] = kInfiniteRank;
        rc.shift[j] = 0;
      } else {
        rc.rank[j] = copies[v->info()].base;
        rc.shift[j] = copies[v->info()].shift;
      }
      if (j > 0 && rc.rank[j] == rc.rank[j - 1]) degenerate = true;
    }
    if (!infinite) {
      const bool frame_only = rc.rank[0] >= in.num_samples;
      rc.cell_in_alpha = alpha.classify(Rt::Cell_handle(c)) != Alpha::EXTERIOR;
      std::array<std::array<double, 3>, 4> p;
      std::array<double, 4> w;
      for (int j = 0; j < 4; ++j) {
        const Wp& q = c->vertex(local[j])->point();
        p[j] = {q.x(), q.y(), q.z()};
        w[j] = q.weight();
      }
      std::array<double, 3> centre;
      double r2 = 0;
      bool ok = frame_only || orthosphere(p, w, centre, r2);
      if (ok && !frame_only) {
        // Any point beyond the padding has weight <= wmax, so it is outside the orthosphere
        // (power > r2) once its z-distance to the centre exceeds sqrt(r2 + wmax). A 1e-6
        // relative margin covers the rounding of the double-precision centre.
        double reach = std::sqrt(std::max(r2 + wmax, 0.0)) * (1 + 1e-6) + 1e-9 * L;
        out.padding_needed = std::max({out.padding_needed, reach - centre[2], centre[2] + reach - L});
        ok = centre[2] - reach >= -pad && centre[2] + reach <= L + pad;
      }
      if (!ok) {
        out.padding_sufficient = false;
        ++out.cells_failing_padding;
      } else if (degenerate && frame_only) {
        // Frame-only cells are not padding-checked (the frame's hull layer makes slivers with
        // huge orthospheres); one that joins a point to its own copy is an artefact of too
        // little padding.
        out.padding_sufficient = false;
        ++out.cells_failing_padding;
      } else if (degenerate) {
        // A true periodic cell with two copies of one point: the period is too short for
        // the samples to form a simplicial complex of the torus.
        out.degenerate = true;
      }
    }
    if (degenerate) continue;
    for (int j = 0; j < 4; ++j) {
      if (alpha.classify(Rt::Facet(c, local[j])) != Alpha::EXTERIOR) rc.facet_in_alpha |= 1 << j;
    }
    for (int e = 0; e < 6; ++e) {
      int a = local[kEdge[e][0]], b = local[kEdge[e][1]];
      if (rc.rank[kEdge[e][1]] == kInfiniteRank) continue;
      if (alpha.classify(Rt::Edge(c, a, b)) != Alpha::EXTERIOR) rc.edge_in_alpha |= 1 << e;
    }
    out.cells.push_back(rc);
  }
  out.extract_seconds = t_extract.seconds();
  return out;
}

int64_t bare_regular_triangulation(const std::vector<std::array<double, 3>>& position,
                                   const std::vector<double>& weight) {
  std::vector<Wp> pts;
  pts.reserve(position.size());
  for (size_t i = 0; i < position.size(); ++i)
    pts.emplace_back(P3(position[i][0], position[i][1], position[i][2]), weight[i]);
  CGAL::Regular_triangulation_3<K> rt(pts.begin(), pts.end());
  return int64_t(rt.number_of_finite_cells());
}

}  // namespace ebcs
