// OmittedCopies against brute force over every shifted copy beyond the padding.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/complex/omitted_copies.h"

namespace ebcs {
namespace {

// The brute-force depth: over all copies k != 0 (|k| <= 3) outside [-pad, L + pad) whose
// power w.r.t. (c, r2) is <= tol, the largest distance beyond the base period.
double brute(const std::vector<std::array<double, 3>>& p, const std::vector<double>& w, double L,
             const std::array<double, 3>& c, double r2, double pad, double tol, int kmax = 3) {
  double deepest = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (int k = -kmax; k <= kmax; ++k) {
      if (k == 0) continue;
      const double z = p[i][2] + k * L;
      if (z >= -pad && z < L + pad) continue;  // inserted
      const double dx = p[i][0] - c[0], dy = p[i][1] - c[1], dz = z - c[2];
      if (dx * dx + dy * dy + dz * dz - w[i] - r2 <= tol)
        deepest = std::max(deepest, z >= L ? z - L : -z);
    }
  return deepest;
}

TEST(OmittedCopies, MatchesBruteForceOnRandomSpheres) {
  std::mt19937_64 g(17);
  const double L = 10;
  std::uniform_real_distribution<double> ux(-5, 5), uz(0, L), uw(0, 0.5), u01(0, 1);
  std::vector<std::array<double, 3>> p;
  std::vector<double> w;
  for (int i = 0; i < 3000; ++i) {
    p.push_back({ux(g), ux(g), uz(g)});
    w.push_back(i % 10 == 0 ? 0.0 : uw(g) * uw(g));
  }
  const OmittedCopies index(p, w, L);
  int conflicts = 0, clear = 0;
  for (int q = 0; q < 3000; ++q) {
    const double pad = 0.05 + 3 * u01(g);
    // Centres near either end of the period (or beyond), radii up to a few units.
    std::array<double, 3> c = {ux(g), ux(g), u01(g) < 0.5 ? -1 + 2 * u01(g) : L - 1 + 2 * u01(g)};
    const double r2 = u01(g) < 0.2 ? -0.2 * u01(g) : 4 * u01(g) * u01(g);
    const double got = index.conflict_depth(c, r2, pad);
    // The index may flag copies within its rounding margin that the exact test would not;
    // compare against brute force with a clear gap either side.
    const double strict = brute(p, w, L, c, r2, pad, -1e-9);
    const double loose = brute(p, w, L, c, r2, pad, 1e-5);
    if (strict > 0) {
      EXPECT_GT(got, 0) << "missed a conflicting copy (query " << q << ")";
      EXPECT_GE(got, strict - 1e-12);
      ++conflicts;
    }
    if (loose == 0) {
      EXPECT_EQ(got, 0) << "false conflict (query " << q << ")";
      ++clear;
    }
    if (got > 0) {
      EXPECT_GE(got, pad - 1e-12);  // a left-out copy lies beyond the padding
    }
  }
  EXPECT_GT(conflicts, 200);
  EXPECT_GT(clear, 200);
}

// A period far shorter than the spheres (a tiny part's theta period beside frame points a
// gripper's width away): a sphere spans hundreds of periods, and the index solves for each
// point's conflicting shifts instead of visiting every period; same answers as brute force.
TEST(OmittedCopies, SpheresSpanningManyPeriods) {
  std::mt19937_64 g(23);
  const double L = 0.01;
  std::uniform_real_distribution<double> ux(-5, 5), uz(0, L), u01(0, 1);
  std::vector<std::array<double, 3>> p;
  std::vector<double> w;
  for (int i = 0; i < 400; ++i) {
    p.push_back({ux(g), ux(g), uz(g)});
    w.push_back(i % 10 == 0 ? 0.0 : 1e-6 * u01(g));
  }
  const OmittedCopies index(p, w, L);
  int conflicts = 0, clear = 0;
  for (int q = 0; q < 300; ++q) {
    const double pad = L * (0.05 + 1.5 * u01(g));
    const std::array<double, 3> c = {ux(g), ux(g), L * (-0.5 + 2 * u01(g))};
    const double r = 0.05 + 2 * u01(g), r2 = r * r;
    const int kmax = int(std::ceil((r + 0.1) / L)) + 3;
    const double got = index.conflict_depth(c, r2, pad);
    const double strict = brute(p, w, L, c, r2, pad, -1e-9, kmax);
    const double loose = brute(p, w, L, c, r2, pad, 1e-5 * (1 + r2), kmax);
    if (strict > 0) {
      EXPECT_GE(got, strict * (1 - 1e-9)) << "query " << q;
      ++conflicts;
    }
    if (loose == 0) {
      EXPECT_EQ(got, 0) << "false conflict (query " << q << ")";
      ++clear;
    }
    EXPECT_LE(got, loose * (1 + 1e-9) + 1e-12) << "query " << q;
  }
  EXPECT_GT(conflicts, 50);
  EXPECT_GT(clear, 20);
}

TEST(OmittedCopies, NothingIsLeftOutOfTwoWholePeriods) {
  std::vector<std::array<double, 3>> p = {{0, 0, 0.5}, {0.1, 0, 9.5}, {0, 0.2, 5}};
  std::vector<double> w = {0.1, 0.2, 0.0};
  const OmittedCopies index(p, w, 10);
  // A sphere reaching well past one period on both sides finds copies with a thin padding,
  // none with a padding of two periods (copies up to |k| = 2 are then all inserted, and the
  // sphere cannot reach |k| = 3).
  EXPECT_GT(index.conflict_depth({0, 0, 5}, 36, 0.5), 0);
  EXPECT_EQ(index.conflict_depth({0, 0, 5}, 36, 20), 0);
  EXPECT_EQ(index.max_weight(), 0.2);
}

}  // namespace
}  // namespace ebcs
