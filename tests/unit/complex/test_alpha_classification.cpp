// The direct alpha = 0 classification of the owned simplices (padded_triangulation_cgal.cpp)
// against CGAL's Fixed_alpha_shape_3 over the whole padded triangulation: identical in-A
// flags for every vertex, edge, triangle and tetrahedron, on random and degenerate inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "common/complex/padded_triangulation.h"
#include "common/complex/periodic_complex.h"
#include "support/complex_compare.h"
#include "support/lifted_points.h"
#include "common/lift/lift.h"

namespace ebcs {
namespace {

constexpr double kScale = 2.0;  // z = 2 theta: exact both ways
const double kPeriod = kTwoPi * kScale;
const BBox kBox{-2.5, -2.5, 2.5, 2.5};

// Points by lifted z, theta = z / kScale.
using Points = test::LiftedPoints;
static_assert(kScale == 2.0, "LiftedPoints lifts with scale 2 by default");

struct ReferenceScope {
  explicit ReferenceScope(bool on) : previous(set_reference_alpha_shape(on)) {}
  ~ReferenceScope() { set_reference_alpha_shape(previous); }
  bool previous;
};

Complex build(const Points& p, bool reference, PeriodicComplexReport* rep = nullptr) {
  ReferenceScope scope(reference);
  PeriodicComplexOptions o;
  return build_periodic_complex(p.x, p.y, p.theta, p.r, kScale, kBox, o, rep);
}

void check_both_ways(const Points& p) {
  PeriodicComplexReport rd, rr;
  Complex direct = build(p, false, &rd);
  Complex reference = build(p, true, &rr);
  EXPECT_EQ(rd.timings["cgal_alpha_shape"], 0.0);  // the direct path really ran
  EXPECT_GT(rr.timings["cgal_alpha_shape"], 0.0);
  size_t in = test::expect_same_complex(direct, reference);
  EXPECT_GT(in, 0u);
}

Points random_balls(int n, unsigned seed, double rmin, double rmax) {
  Points p;
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-2, 2), t(0, kPeriod), r(rmin, rmax);
  for (int i = 0; i < n; ++i) p.add(u(g), u(g), t(g), r(g));
  return p;
}

TEST(AlphaClassification, RandomBallsSeveralSeeds) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    check_both_ways(random_balls(1000, seed, 0.05, 0.3));
  }
}

TEST(AlphaClassification, RandomBallsWideRadiusRange) {
  // Large and small balls together: hidden points and vertices that are not Gabriel (their
  // centre has a smaller power distance to a neighbour than to themselves).
  check_both_ways(random_balls(2000, 9, 0.0, 0.6));
}

TEST(AlphaClassification, SmallBallsNextToBigOnes) {
  Points p;
  std::mt19937_64 g(17);
  std::uniform_real_distribution<double> u(-1.8, 1.8), t(0, kPeriod), dir(-1, 1);
  for (int i = 0; i < 300; ++i) {
    double cx = u(g), cy = u(g), cz = t(g);
    p.add(cx, cy, cz, 0.5);
    double dx = dir(g), dy = dir(g), dz = dir(g), norm = std::sqrt(dx * dx + dy * dy + dz * dz);
    double d = 0.45 / norm;  // inside the big ball's power, still not hidden
    p.add(cx + dx * d, cy + dy * d, std::fmod(cz + dz * d + kPeriod, kPeriod), 0.1);
  }
  check_both_ways(p);
}

// A lattice with equal weights: cospherical vertices everywhere, and with these radii the
// smallest orthospheres of edges (touching balls), lattice squares or cubes have squared
// radius exactly or nearly 0.
TEST(AlphaClassification, GridWithEqualWeights) {
  const double h = 0.5;
  for (double radius : {0.5 * h, 0.5 * std::sqrt(2.0) * h, 0.5 * std::sqrt(3.0) * h}) {
    SCOPED_TRACE(radius);
    Points p;
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j)
        for (int k = 0; k * h < kPeriod - 1e-9; ++k) p.add(i * h, j * h, k * h, radius);
    check_both_ways(p);
  }
}

// Touching pairs: two balls whose distance is exactly the sum of their radii (exact binary
// fractions), scattered with gaps.
TEST(AlphaClassification, TouchingBalls) {
  Points p;
  std::mt19937_64 g(23);
  std::uniform_int_distribution<int> cell(-14, 14), layer(0, 95);
  for (int i = 0; i < 800; ++i) {
    double cx = cell(g) * 0.125, cy = cell(g) * 0.125, cz = layer(g) * 0.125;
    p.add(cx, cy, cz, 0.0625);
    p.add(cx + 0.125, cy, cz, 0.0625);
  }
  check_both_ways(p);
}

// The raw per-cell flags of triangulate_padded, frame-free, both ways, including the base
// vertices' flags and the infinite cells.
TEST(AlphaClassification, RawCellsOfThePaddedTriangulation) {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-2, 2), t(0, kPeriod), r(0.0, 0.4);
  PaddedTriangulationInput in;
  in.period = kPeriod;
  in.padding = 0.5 * kPeriod;
  for (int i = 0; i < 1500; ++i) {
    in.position.push_back({u(g), u(g), t(g)});
    double rr = r(g);
    in.weight.push_back(rr * rr);
  }
  std::sort(in.position.begin(), in.position.end());
  in.num_samples = int32_t(in.position.size());
  PaddedTriangulation direct = triangulate_padded(in);
  in.reference_alpha_shape = true;
  PaddedTriangulation reference = triangulate_padded(in);
  EXPECT_EQ(direct.base_vertex_present, reference.base_vertex_present);
  EXPECT_EQ(direct.base_vertex_in_alpha, reference.base_vertex_in_alpha);
  auto key = [](const RawCell& c) { return std::make_tuple(c.rank, c.shift); };
  auto sorted = [&](std::vector<RawCell> v) {
    std::sort(v.begin(), v.end(),
              [&](const RawCell& a, const RawCell& b) { return key(a) < key(b); });
    return v;
  };
  std::vector<RawCell> a = sorted(direct.cells), b = sorted(reference.cells);
  ASSERT_EQ(a.size(), b.size());
  size_t in_alpha = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(key(a[i]), key(b[i]));
    EXPECT_EQ(a[i].cell_in_alpha, b[i].cell_in_alpha) << i;
    EXPECT_EQ(a[i].facet_in_alpha, b[i].facet_in_alpha) << i;
    EXPECT_EQ(a[i].edge_in_alpha, b[i].edge_in_alpha) << i;
    in_alpha += a[i].cell_in_alpha + (a[i].facet_in_alpha != 0) + (a[i].edge_in_alpha != 0);
  }
  EXPECT_GT(in_alpha, 100u);
  EXPECT_EQ(direct.finite_cells_total, reference.finite_cells_total);
  EXPECT_EQ(direct.padding_sufficient, reference.padding_sufficient);
}

}  // namespace
}  // namespace ebcs
