#include "common/cages/refinement_targets.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ebcs {

namespace {

template <size_t K>
RefinementTarget around(const Complex& c, const std::array<int32_t, K>& v,
                        const std::array<int8_t, K>& shift, double scale) {
  std::array<std::array<double, 3>, K> p;
  RefinementTarget t;
  for (size_t k = 0; k < K; ++k) {
    p[k] = c.vertex_position[size_t(v[k])];
    p[k][2] += double(shift[k]) * c.period;
    for (int d = 0; d < 3; ++d) t.center[size_t(d)] += p[k][size_t(d)] / double(K);
  }
  double r = 0;
  for (size_t k = 0; k < K; ++k) {
    double s = 0;
    for (int d = 0; d < 3; ++d) s += std::pow(p[k][size_t(d)] - t.center[size_t(d)], 2);
    r = std::max(r, std::sqrt(s));
  }
  t.half_width = scale * r;
  return t;
}

}  // namespace

std::vector<RefinementTarget> refinement_targets(const Complex& c, const Filtration& f,
                                                 const PersistenceResult& pr,
                                                 const DirectionCages& cages,
                                                 const RefinementTargetOptions& o) {
  std::vector<RefinementTarget> out;
  const VoidStructure& voids = pr.voids;
  const size_t nt = c.num_tetrahedra();
  if (voids.escape_triangle.size() != nt || voids.caged_component.size() != nt) return out;
  std::vector<uint8_t> pocket(nt);
  const double quantum = rounding_tolerance(f);
  int done = 0;
  for (const Cage& cage : cages.cages) {
    if (done++ >= o.cages) break;
    // The cage's component when it joins the outside (or, complete, its caged component).
    for (size_t t = 0; t < nt; ++t)
      pocket[t] =
          !c.tetrahedron_in_alpha[t] &&
          (cage.escape_event >= 0 ? voids.escape_triangle[t] == cage.escape_event
                                  : voids.caged_component[t] == int32_t(-1 - cage.escape_event));
    if (cage.escape_event >= 0 && std::isfinite(cage.escape_level)) {
      // Passages: boundary triangles of the component, from its escape level up (within
      // rounding: a triangle capped by the same edge as the escape triangle is a passage too).
      const double lo = cage.escape_level,
                   hi = cage.escape_level + o.level_window * std::max(cage.escape_energy, 0.0);
      std::vector<std::pair<double, int32_t>> cand;
      for (size_t t = 0; t < nt; ++t) {
        if (!pocket[t]) continue;
        for (int32_t tr : c.tetrahedron_triangles[t]) {
          const auto& cof = c.triangle_cofaces[size_t(tr)];
          const int32_t other = cof[0] == int32_t(t) ? cof[1] : cof[0];
          if (other != kOutside && pocket[size_t(other)]) continue;
          const double v = f.value[2][size_t(tr)];
          if (v >= lo - quantum && v <= hi + quantum) cand.push_back({v, tr});
        }
      }
      // Values equal up to rounding are ordered by index: the targets must not depend on the
      // scene's scale (a different rounding of the same values).
      for (auto& x : cand) x.first = near_tie_key(x.first, quantum);
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
      for (size_t i = 0; i < cand.size() && int(i) < o.passages; ++i) {
        const size_t tr = size_t(cand[i].second);
        out.push_back(around(c, c.triangles[tr], c.triangle_shift[tr], o.scale));
      }
    }
    // Bottoms: the lowest free tetrahedra of the component.
    std::vector<std::pair<double, int32_t>> low;
    for (size_t t = 0; t < nt; ++t)
      if (pocket[t]) low.push_back({f.value[3][t], int32_t(t)});
    const size_t keep = std::min(low.size(), size_t(std::max(o.bottoms, 0)));
    std::partial_sort(low.begin(), low.begin() + keep, low.end());
    for (size_t i = 0; i < keep; ++i) {
      const size_t t = size_t(low[i].second);
      out.push_back(around(c, c.tetrahedra[t], c.tetrahedron_shift[t], o.scale));
    }
  }
  return out;
}

}  // namespace ebcs
