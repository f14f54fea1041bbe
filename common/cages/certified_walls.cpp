#include "common/cages/certified_walls.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/collision/simplex_certificate.h"

namespace ebcs {

namespace {

template <size_t K>
void certify(const Complex& c, const SimplexCertificate& cert,
             const std::vector<SimplexCertificate::Depths>& depths,
             const std::vector<std::array<int32_t, K>>& simplices,
             const std::vector<std::array<int8_t, K>>& shifts, const std::vector<uint8_t>& in_alpha,
             const std::vector<uint8_t>* candidate, double position_error,
             std::vector<uint8_t>& out, int64_t& count) {
  out.assign(simplices.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, simplices.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      std::array<double, 3> corners[K];
                      const SimplexCertificate::Depths* d[K];
                      for (size_t i = r.begin(); i != r.end(); ++i) {
                        if (in_alpha[i]) continue;  // +inf already
                        if (candidate && !(*candidate)[i]) continue;
                        bool all = true;
                        for (size_t k = 0; k < K && all; ++k) {
                          const int32_t v = simplices[i][k];
                          d[k] = &depths[size_t(v)];
                          all = !d[k]->empty();
                          corners[k] = shifted_vertex_position(c, v, shifts[i][k]);
                        }
                        if (all && cert.certifies(corners, d, int(K), position_error)) out[i] = 1;
                      }
                    });
  count = std::count(out.begin(), out.end(), uint8_t(1));
}

}  // namespace

WholeInCollision certify_walls(const Complex& c, const CollisionChecker& checker,
                               const RadiusRule& rule) {
  WholeInCollision walls;
  const size_t nv = c.num_vertices();
  const SimplexCertificate cert(checker, rule.theta_scale, rule.eps);
  std::vector<SimplexCertificate::Depths> depths(nv);
  // The corners' rounding: a shifted corner is the vertex's lifted position plus a multiple of
  // the period, each coordinate rounded a few times at magnitude M (as the cover bounds take
  // it, 64 eps M); the depths are those of the vertex's own position.
  double mag = 0;
  for (const auto& p : c.vertex_position)
    for (double x : p) mag = std::max(mag, std::fabs(x));
  mag += 2 * std::fabs(c.period);
  const double position_error = 64 * std::numeric_limits<double>::epsilon() * mag;
  auto is_sample = [&](size_t v) { return c.vertex_sample[v] >= 0 && c.vertex_radius[v] > 0; };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v)
      if (is_sample(v)) cert.evaluate(c.vertex_position[v], depths[v]);
  });
  for (size_t v = 0; v < nv; ++v) walls.evaluations += is_sample(v);
  certify<2>(c, cert, depths, c.edges, c.edge_shift, c.edge_in_alpha, nullptr, position_error,
             walls.edge, walls.edges);
  certify<3>(c, cert, depths, c.triangles, c.triangle_shift, c.triangle_in_alpha, nullptr,
             position_error, walls.triangle, walls.triangles);
  // Pockets: tetrahedra outside A whose four triangles are each in A or certified. Whatever
  // their own bound, no free path enters or leaves them, so each was a void of its own that
  // never escapes (a pair born at +inf; about two in three of the tetrahedra outside A, obj1 in
  // the jaw at 200,000 samples). Certified whole, a pocket holds no free pose: +inf is its
  // exact value. Only pockets are tried, so no other simplex's value changes, and neither does
  // anything the finite levels decide (a pocket's cell meets no finite triangle).
  const size_t nt = c.num_tetrahedra();
  std::vector<uint8_t> pocket(nt, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nt, 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t t = r.begin(); t != r.end(); ++t) {
                        if (c.tetrahedron_in_alpha[t]) continue;
                        bool closed = true;
                        for (const int32_t f : c.tetrahedron_triangles[t])
                          closed = closed && f >= 0 && size_t(f) < c.num_triangles() &&
                                   (c.triangle_in_alpha[size_t(f)] || walls.triangle[size_t(f)]);
                        pocket[t] = closed;
                      }
                    });
  certify<4>(c, cert, depths, c.tetrahedra, c.tetrahedron_shift, c.tetrahedron_in_alpha, &pocket,
             position_error, walls.tetrahedron, walls.tetrahedra);
  return walls;
}

}  // namespace ebcs
