// The simplex certificate (common/collision/simplex_certificate.h) and the cover bounds'
// certifier hook (common/persistence/cover_bounds.h): a certified edge or triangle of poses
// has no collision-free pose (dense points, exact checker) on random convex scenes; the
// rotation term is needed (two colliding corners around a free middle are refused); and the
// bounds drop exactly the pieces a certifier vouches for.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/collision/collision_checker.h"
#include "common/collision/simplex_certificate.h"
#include "common/lift/lift.h"
#include "common/persistence/cover_bounds.h"

namespace ebcs {
namespace {

using P3 = std::array<double, 3>;

ConvexPiece piece(std::vector<Vec2> v) {
  ConvexPiece p;
  p.vertices = std::move(v);
  p.box = bounding_box(p.vertices);
  return p;
}

// A random convex polygon (CCW): points on an ellipse around c.
ConvexPiece random_convex(std::mt19937_64& rng, Vec2 c, double rx, double ry, int n) {
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  std::vector<double> a(static_cast<size_t>(n));
  for (double& x : a) x = u(rng);
  std::sort(a.begin(), a.end());
  std::vector<Vec2> v;
  for (double t : a) v.push_back({c.x + rx * std::cos(t), c.y + ry * std::sin(t)});
  return piece(v);
}

P3 mix(const P3* corner, int n, const double* l) {
  P3 p{0, 0, 0};
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) p[size_t(d)] += l[k] * corner[k][size_t(d)];
  return p;
}

// Every grid point of the simplex (n = 2: edge, 3: triangle) collides.
bool all_in_collision(const CollisionChecker& checker, const P3* corner, int n, double s,
                      int steps) {
  for (int a = 0; a <= steps; ++a)
    for (int b = 0; b <= (n == 3 ? steps - a : 0); ++b) {
      const double l1 = double(a) / steps, l2 = double(b) / steps;
      const double l[3] = {1 - l1 - l2, l1, l2};
      if (!checker.in_collision(unlift(mix(corner, n, l), s))) return false;
    }
  return true;
}

TEST(SimplexCertificate, CertifiedSimplicesHoldNoFreePose) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int certified = 0, refused = 0;
  for (int scene = 0; scene < 40; ++scene) {
    // Part pieces away from the origin (so rotation moves them), gripper pieces, some thin.
    std::vector<ConvexPiece> part = {random_convex(rng, {3 + u(rng), u(rng)}, 1, 0.3 + 0.2 * u(rng), 5),
                                     random_convex(rng, {-2 + u(rng), 2 * u(rng)}, 0.6, 0.6, 4)};
    std::vector<ConvexPiece> gripper = {random_convex(rng, {0, 0}, 0.15 + 0.1 * u(rng), 2, 6),
                                        random_convex(rng, {1.5, 1}, 1, 0.5, 5)};
    const CollisionChecker checker(part, gripper);
    const double s = 1 + 2 * (scene % 3);  // theta scale
    const SimplexCertificate cert(checker, s, 1e-9);
    for (int trial = 0; trial < 200; ++trial) {
      // Corners around a random colliding pose.
      P3 c0;
      do {
        c0 = {3 * u(rng), 3 * u(rng), s * M_PI * u(rng)};
      } while (!checker.in_collision(unlift(c0, s)));
      const double size = 0.02 + 0.4 * std::fabs(u(rng));
      const int n = trial % 2 ? 3 : 2;
      P3 corner[3];
      for (int k = 0; k < n; ++k)
        corner[k] = {c0[0] + size * u(rng), c0[1] + size * u(rng), c0[2] + size * u(rng)};
      SimplexCertificate::Depths d[3];
      const SimplexCertificate::Depths* dp[3];
      for (int k = 0; k < n; ++k) cert.evaluate(corner[k], d[k]), dp[k] = &d[k];
      if (!cert.certifies(corner, dp, n, 0)) {
        ++refused;
        continue;
      }
      ++certified;
      ASSERT_TRUE(all_in_collision(checker, corner, n, s, n == 3 ? 30 : 300))
          << "scene " << scene << " trial " << trial << ": a certified simplex has a free pose";
    }
  }
  // Both outcomes happen, so the check above tests something.
  EXPECT_GT(certified, 500);
  EXPECT_GT(refused, 500);
}

// A small piece far from the rotation centre, two corners at which it sits in a small
// gripper square, and a middle pose (the chord of its arc) at which it is clear of it: both
// corners collide with depth to spare, yet the certificate must refuse the edge. Without the
// rotation term it would not.
TEST(SimplexCertificate, RotationTermRefusesCollidingCornersAroundAFreeMiddle) {
  const double R = 10, h = 0.05, delta = 0.5;
  const std::vector<ConvexPiece> part = {piece({{R - 0.02, -0.02}, {R + 0.02, -0.02}, {R, 0.02}})};
  const std::vector<ConvexPiece> gripper = {piece({{-h, -h}, {h, -h}, {h, h}, {-h, h}})};
  const CollisionChecker checker(part, gripper);
  const double s = 1;
  const SimplexCertificate cert(checker, s, 1e-12);
  // Pose with theta t that puts part point (R, 0) at the origin: t = -R (cos t, sin t).
  auto corner = [&](double t) { return P3{-R * std::cos(t), -R * std::sin(t), s * t}; };
  const P3 c[2] = {corner(-delta / 2), corner(delta / 2)};
  SimplexCertificate::Depths d[2];
  for (int k = 0; k < 2; ++k) cert.evaluate(c[k], d[k]);
  ASSERT_EQ(d[0].size(), 1u);
  ASSERT_EQ(d[1].size(), 1u);
  EXPECT_GT(d[0][0].depth, 0.03);
  EXPECT_GT(d[1][0].depth, 0.03);
  const double l[2] = {0.5, 0.5};
  EXPECT_FALSE(checker.in_collision(unlift(mix(c, 2, l), s))) << "the setup needs a free middle";
  const SimplexCertificate::Depths* dp[2] = {&d[0], &d[1]};
  EXPECT_FALSE(cert.certifies(c, dp, 2, 0));
  EXPECT_GT(cert.rotation_error(0, delta), d[0][0].depth);
  // The same corners a little apart in theta are certified (the term shrinks with it).
  const P3 near[2] = {corner(-0.002), corner(0.002)};
  for (int k = 0; k < 2; ++k) cert.evaluate(near[k], d[k]);
  EXPECT_TRUE(cert.certifies(near, dp, 2, 0));
}

// The first-order term: a unit square about the origin turned by +-0.2 rad pokes a corner
// 0.13 into a wall that its face, unturned, misses by 0.05 (its support along the wall's
// normal is a kink: first order in the angle, lambda = 1 here). The edge between the two turned
// poses (same translation) has that free middle.
TEST(SimplexCertificate, FirstOrderTermRefusesAKinkedSupport) {
  const std::vector<ConvexPiece> part = {piece({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})};
  const std::vector<ConvexPiece> gripper = {piece({{0, -5}, {5, -5}, {5, 5}, {0, 5}})};
  const CollisionChecker checker(part, gripper);
  const SimplexCertificate cert(checker, 1, 1e-12);
  const P3 c[2] = {{-1.05, 0, -0.2}, {-1.05, 0, 0.2}};
  SimplexCertificate::Depths d[2];
  for (int k = 0; k < 2; ++k) cert.evaluate(c[k], d[k]);
  ASSERT_EQ(d[0].size(), 1u);
  ASSERT_EQ(d[1].size(), 1u);
  EXPECT_GT(d[0][0].depth, 0.12);
  EXPECT_GT(d[1][0].depth, 0.12);
  const double l[2] = {0.5, 0.5};
  EXPECT_FALSE(checker.in_collision(unlift(mix(c, 2, l), 1))) << "the setup needs a free middle";
  const SimplexCertificate::Depths* dp[2] = {&d[0], &d[1]};
  EXPECT_FALSE(cert.certifies(c, dp, 2, 0));
}

TEST(SimplexCertificate, DifferentPairsAtTheCornersAreNotEnough) {
  // Two gripper squares side by side with a gap; corners in different squares.
  const std::vector<ConvexPiece> part = {piece({{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}})};
  const std::vector<ConvexPiece> gripper = {piece({{-2, -1}, {-0.5, -1}, {-0.5, 1}, {-2, 1}}),
                                            piece({{0.5, -1}, {2, -1}, {2, 1}, {0.5, 1}})};
  const CollisionChecker checker(part, gripper);
  const SimplexCertificate cert(checker, 1, 1e-12);
  const P3 c[2] = {{-1, 0, 0}, {1, 0, 0}};
  SimplexCertificate::Depths d[2];
  for (int k = 0; k < 2; ++k) cert.evaluate(c[k], d[k]);
  const SimplexCertificate::Depths* dp[2] = {&d[0], &d[1]};
  EXPECT_FALSE(cert.certifies(c, dp, 2, 0));
  const P3 same[2] = {{-1, 0, 0}, {-1.2, 0.3, 0}};
  for (int k = 0; k < 2; ++k) cert.evaluate(same[k], d[k]);
  EXPECT_TRUE(cert.certifies(same, dp, 2, 0));
}

// A certifier for the half-space x < x0 (convex, so a piece is in it when its corners are).
class HalfSpace final : public CoverCertifier {
 public:
  explicit HalfSpace(double x0) : x0_(x0) {}
  bool free(int32_t) const override { return false; }
  int32_t evaluate(const P3& p) override {
    xs_.push_back(p[0]);
    return int32_t(xs_.size() - 1);
  }
  bool certifies(const int32_t* h, const P3*, int n, double) override {
    for (int k = 0; k < n; ++k)
      if (!(xs_[size_t(h[k])] < x0_)) return false;
    return true;
  }
  size_t evaluated() const { return xs_.size(); }

 private:
  double x0_;
  std::vector<double> xs_;
};

TEST(CoverCertifier, BoundsDropWhatTheCertifierVouchesFor) {
  // P = x and the half-space x < x0 certified: the lowest free point is at x = x0.
  const P3 tri[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5}};
  const double pot[3] = {0, 1, 0};
  const CoverBalls none{};
  for (const double x0 : {0.3, 0.55, 0.8}) {
    HalfSpace cert(x0);
    const double b = covered_triangle_bound(tri, pot, none, 1, std::numeric_limits<double>::infinity(),
                                            TriangleCoverBudget{9, 100000}, nullptr, &cert);
    EXPECT_LE(b, x0) << x0;
    EXPECT_GE(b, x0 - 2.0 / 512) << x0;
    EXPECT_GT(cert.evaluated(), 0u);
    const P3 edge[2] = {{0, 0, 0}, {1, 0, 0}};
    const double eb = covered_edge_bound(edge, pot, none, 1, nullptr, &cert);
    EXPECT_LE(eb, x0) << x0;
    EXPECT_GE(eb, x0 - 2.0 / 4096) << x0;
  }
  // Everything certified: +inf for both.
  HalfSpace all(2);
  EXPECT_EQ(covered_triangle_bound(tri, pot, none, 1, std::numeric_limits<double>::infinity(), {},
                                   nullptr, &all),
            kFullyCovered);
  const P3 edge[2] = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(covered_edge_bound(edge, pot, none, 1, nullptr, &all), kFullyCovered);
  // Nothing certified: the bound without a certifier.
  HalfSpace nothing(-1);
  CoverBalls one;
  one.add({0, 0, 0}, 0.25);
  EXPECT_EQ(covered_edge_bound(edge, pot, one, 1, nullptr, &nothing),
            covered_edge_bound(edge, pot, one, 1));
  // Balls and certified segments together extend the run: [0, 0.25] by the ball, then the
  // half-space x < 0.6.
  HalfSpace to(0.6);
  const double both = covered_edge_bound(edge, pot, one, 1, nullptr, &to);
  EXPECT_LE(both, 0.6);
  EXPECT_GE(both, 0.6 - 2.0 / 4096);
}

}  // namespace
}  // namespace ebcs
