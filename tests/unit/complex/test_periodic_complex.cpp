// The periodic weighted alpha complex on constructed point sets with known topology.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numeric>
#include <random>

#include "common/complex/periodic_complex.h"
#include "common/lift/lift.h"
#include "support/betti.h"
#include "support/complex_compare.h"
#include "support/lifted_points.h"

namespace ebcs {
namespace {

// Theta scale of the constructed cases: the period 2 pi * 2 is longer than the box is wide,
// so even these sparse point sets triangulate the torus without self-loops.
constexpr double kScale = 2.0;
const double kPeriod = kTwoPi * kScale;

// Points by lifted z, theta = z / kScale.
using Points = test::LiftedPoints;
static_assert(kScale == 2.0, "LiftedPoints lifts with scale 2 by default");

// Sparse filler points with tiny balls, so the triangulation is well spread out; they are
// isolated vertices of A and change no Betti number beyond b0.
void add_filler(Points& p, int count, double half, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-half, half), t(0, kPeriod);
  for (int i = 0; i < count; ++i) p.add(u(g), u(g), t(g), 1e-4);
}

const BBox kBox{-2.5, -2.5, 2.5, 2.5};

Complex build(const Points& p, double theta_scale = kScale, PeriodicComplexReport* rep = nullptr,
              double initial_padding = PeriodicComplexOptions().initial_padding_fraction) {
  PeriodicComplexOptions o;
  o.initial_padding_fraction = initial_padding;
  return build_periodic_complex(p.x, p.y, p.theta, p.r, theta_scale, kBox, o, rep);
}

void expect_manifold(const Complex& c) {
  std::vector<int> seen(c.num_tetrahedra(), 0);
  for (const auto& cf : c.triangle_cofaces) {
    EXPECT_TRUE(cf[0] == kOutside || cf[0] < cf[1]);
    for (int32_t t : cf)
      if (t != kOutside) ++seen[t];
  }
  for (int s : seen) EXPECT_EQ(s, 4);
}

TEST(PeriodicComplex, RingOfBallsHasOneLoop) {
  Points p;
  const int n = 48;
  for (int i = 0; i < n; ++i) {
    double a = kTwoPi * i / n;
    p.add(std::cos(a), std::sin(a), 3.0, 0.16);  // neighbours 0.13 apart: overlapping
  }
  PeriodicComplexReport rep;
  Complex c = build(p, kScale, &rep);
  EXPECT_EQ(rep.euler_whole, 0);
  EXPECT_EQ(c.euler_characteristic(), 0);
  expect_manifold(c);
  auto b = test::alpha_betti_numbers(c);
  EXPECT_EQ(b[0], 1);
  EXPECT_EQ(b[1], 1);
  EXPECT_EQ(b[2], 0);
}

TEST(PeriodicComplex, HollowShellHasOneVoid) {
  Points p;
  const int n = 600;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {  // Fibonacci sphere of radius 1 around (0, 0, z = 3)
    double zz = 1 - 2 * (i + 0.5) / n, rr = std::sqrt(1 - zz * zz), a = golden * i;
    p.add(rr * std::cos(a), rr * std::sin(a), 3.0 + zz, 0.2);
  }
  PeriodicComplexReport rep;
  Complex c = build(p, kScale, &rep);
  EXPECT_EQ(rep.euler_whole, 0);
  EXPECT_EQ(c.euler_characteristic(), 0);
  expect_manifold(c);
  auto b = test::alpha_betti_numbers(c);
  EXPECT_EQ(b[0], 1);
  EXPECT_EQ(b[1], 0);
  EXPECT_EQ(b[2], 1);
}

// A tube of balls around the whole theta circle: A is a torus (circle x S^1), so b1 = 2 and
// the free inside is a void that wraps around theta: exactly what stacked copies miss.
TEST(PeriodicComplex, ShellAroundTheWholeThetaCircleIsATorus) {
  Points p;
  const int na = 24, nz = 60;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < na; ++i) {
      double a = kTwoPi * (i + 0.5 * (k % 2)) / na;
      p.add(std::cos(a), std::sin(a), kPeriod * k / nz, 0.25);
    }
  PeriodicComplexReport rep;
  Complex c = build(p, kScale, &rep);
  EXPECT_EQ(rep.euler_whole, 0);
  EXPECT_EQ(c.euler_characteristic(), 0);
  expect_manifold(c);
  auto b = test::alpha_betti_numbers(c);
  EXPECT_EQ(b[0], 1);
  EXPECT_EQ(b[1], 2);
  EXPECT_EQ(b[2], 1);
}

TEST(PeriodicComplex, WholeTriangulationIsASolidTorus) {
  Points p;
  add_filler(p, 3000, 2.0, 7);
  PeriodicComplexReport rep;
  Complex c = build(p, kScale, &rep);
  EXPECT_EQ(rep.euler_whole, 0);
  EXPECT_EQ(c.euler_characteristic(), 0);
  expect_manifold(c);
  // Everything (all simplices, A or not) of the sample-only part plus the outside: its
  // Betti numbers with all simplices kept are those of the region they cover; the whole
  // triangulation's are checked through the Euler characteristic above.
  EXPECT_GT(c.num_tetrahedra(), 3000u);
}

Points random_balls(int n, unsigned seed) {
  Points p;
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-2, 2), t(0, kPeriod), r(0.05, 0.3);
  for (int i = 0; i < n; ++i) p.add(u(g), u(g), t(g), r(g));
  return p;
}

// Positions: a whole-turn shift of theta rounds z.
void expect_same(const Complex& a, const Complex& b, bool same_sample_index) {
  test::expect_same_complex(a, b, {same_sample_index, 1e-12});
}

TEST(PeriodicComplex, InvariantUnderPermutationShiftAndThreads) {
  Points p = random_balls(3000, 11);
  Complex base = build(p);

  Points perm;
  std::vector<size_t> idx(p.x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::shuffle(idx.begin(), idx.end(), std::mt19937_64(3));
  for (size_t i : idx) perm.add(p.x[i], p.y[i], p.theta[i] * kScale, p.r[i]);
  Complex permuted = build(perm);
  expect_same(base, permuted, false);
  for (size_t v = 0; v < base.num_vertices(); ++v) {
    if (base.vertex_sample[v] < 0) {  // frame vertex
      EXPECT_EQ(permuted.vertex_sample[v], -1);
      continue;
    }
    EXPECT_EQ(idx[permuted.vertex_sample[v]], size_t(base.vertex_sample[v]));
  }

  Points shifted = p;
  for (double& t : shifted.theta) t += kTwoPi;  // one whole turn
  expect_same(base, build(shifted), true);

  // The slabs follow the threads (kAutoSlabs): one slab on one thread, two on two.
  Complex one, two;
  PeriodicComplexReport rep_one, rep_two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = build(p, kScale, &rep_one);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = build(p, kScale, &rep_two);
  }
  EXPECT_EQ(rep_one.slabs, 1);
  EXPECT_EQ(rep_two.slabs, 2);
  expect_same(one, two, true);
  expect_same(base, one, true);
}

// A padding far too thin at first grows by inserting the wider band into the same
// triangulation: the result equals a padding wide enough from the start.
TEST(PeriodicComplex, GrownPaddingEqualsAWidePaddingFromTheStart) {
  Points p = random_balls(2000, 5);
  PeriodicComplexReport thin, wide;
  const Complex a = build(p, kScale, &thin, 0.002);
  const Complex b = build(p, kScale, &wide, 0.6);
  EXPECT_GT(thin.padding_attempts, 1);
  EXPECT_EQ(wide.padding_attempts, 1);
  EXPECT_GT(thin.padding, 0.002 * kPeriod);
  expect_same(a, b, true);
  EXPECT_EQ(thin.euler_whole, 0);
}

// Cells whose padding suffices but whose faces do not match are triangulated afresh with a
// wider padding (the first triangulation is freed before the faces are matched): the same
// complex as one attempt.
TEST(PeriodicComplex, FreshTriangulationAfterAFaceMismatchGivesTheSameComplex) {
  Points p = random_balls(2000, 7);
  PeriodicComplexOptions o;
  PeriodicComplexReport once, again;
  const Complex a = build_periodic_complex(p.x, p.y, p.theta, p.r, kScale, kBox, o, &once);
  o.failed_face_matches_for_tests = 1;
  const Complex b = build_periodic_complex(p.x, p.y, p.theta, p.r, kScale, kBox, o, &again);
  EXPECT_EQ(once.padding_attempts, 1);
  EXPECT_EQ(again.padding_attempts, 2);
  EXPECT_GT(again.padding, once.padding);
  expect_same(a, b, true);
}

// The period cut into 1, 2 or 3 slabs triangulated separately: the same complex.
TEST(PeriodicComplex, SlabsDoNotChangeTheComplex) {
  const Points p = random_balls(2500, 9);
  std::vector<Complex> c;
  for (int slabs : {1, 2, 3}) {
    for (double pad : {0.02, 0.3}) {
      PeriodicComplexOptions o;
      o.slabs = slabs;
      o.initial_padding_fraction = pad;
      PeriodicComplexReport rep;
      c.push_back(build_periodic_complex(p.x, p.y, p.theta, p.r, kScale, kBox, o, &rep));
      EXPECT_EQ(rep.euler_whole, 0) << slabs << " slabs";
    }
  }
  for (size_t i = 1; i < c.size(); ++i) expect_same(c[0], c[i], true);
}

// Random points of simplices in A lie in the union of their own vertices' balls (with the
// periodic shifts applied): A is inside the union of balls.
TEST(PeriodicComplex, AlphaSimplicesLieInTheirBalls) {
  Points p = random_balls(2000, 5);
  Complex c = build(p);
  std::mt19937_64 g(1);
  std::exponential_distribution<double> e(1.0);
  const double L = c.period;
  auto check = [&](const int32_t* v, const int8_t* s, int k) {
    for (int trial = 0; trial < 20; ++trial) {
      double w[4], sum = 0;
      for (int i = 0; i < k; ++i) sum += (w[i] = e(g));
      double q[3] = {0, 0, 0};
      for (int i = 0; i < k; ++i)
        for (int d = 0; d < 3; ++d)
          q[d] += w[i] / sum * (c.vertex_position[v[i]][d] + (d == 2 ? s[i] * L : 0));
      bool inside = false;
      for (int i = 0; i < k && !inside; ++i) {
        double d2 = 0;
        for (int d = 0; d < 3; ++d) {
          double diff = q[d] - (c.vertex_position[v[i]][d] + (d == 2 ? s[i] * L : 0));
          d2 += diff * diff;
        }
        inside = d2 <= c.vertex_radius[v[i]] * c.vertex_radius[v[i]] * (1 + 1e-9);
      }
      EXPECT_TRUE(inside);
    }
  };
  int checked = 0;
  for (size_t i = 0; i < c.num_tetrahedra(); ++i)
    if (c.tetrahedron_in_alpha[i])
      check(c.tetrahedra[i].data(), c.tetrahedron_shift[i].data(), 4), ++checked;
  for (size_t i = 0; i < c.num_triangles(); ++i)
    if (c.triangle_in_alpha[i])
      check(c.triangles[i].data(), c.triangle_shift[i].data(), 3), ++checked;
  for (size_t i = 0; i < c.num_edges(); ++i)
    if (c.edge_in_alpha[i]) check(c.edges[i].data(), c.edge_shift[i].data(), 2), ++checked;
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace ebcs
