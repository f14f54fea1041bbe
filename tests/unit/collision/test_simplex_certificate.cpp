// The simplex certificate (common/collision/simplex_certificate.h) and the cover bounds'
// certifier hook (common/persistence/cover_bounds.h): a certified edge or triangle of poses
// has no collision-free pose (dense points, exact checker) on random convex scenes; the
// rotation term is needed (two colliding corners around a free middle are refused); and the
// bounds drop exactly the pieces a certifier vouches for; the separating axes certify a thin
// wall across its whole thickness and nothing with a free pose on thin random scenes.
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

// A bar 2 x t about the rotation centre, nearly parallel to a plate t thick (the thin cups of
// issue 31): the collision space there is a wall 2 t thick at theta exactly parallel, wider
// on either side. Corners spread across the wall at angles of both signs are certified by the
// separating axes (each long side of the bar witnesses one side of the plate) though every
// depth is below the depths' rotation term; corners that collide only because they are turned
// (outside the wall's waist, around a free middle) are refused.
TEST(SimplexCertificate, AxesCertifyAThinWallAcrossItsWholeThickness) {
  const double t = 0.02, x0 = -3.01;  // the plate's centre line
  const std::vector<ConvexPiece> part = {piece({{-1, -t / 2}, {1, -t / 2}, {1, t / 2}, {-1, t / 2}})};
  const std::vector<ConvexPiece> gripper = {piece({{x0 - t / 2, -2.5}, {x0 + t / 2, -2.5}, {x0 + t / 2, 1}, {x0 - t / 2, 1}})};
  const CollisionChecker checker(part, gripper);
  const double s = std::sqrt(2.0), up = M_PI / 2;
  const SimplexCertificate cert(checker, s, 1e-9);
  auto at = [&](double e, double y, double delta) { return P3{x0 + e, y, s * (up + delta)}; };
  // One corner parallel in the middle of the wall, two turned 0.04 either way: D = 0.08.
  const P3 wall[3] = {at(0.012, 0, 0.04), at(-0.012, 0.03, -0.04), at(0.005, -0.03, 0)};
  SimplexCertificate::Depths d[3];
  const SimplexCertificate::Depths* dp[3] = {&d[0], &d[1], &d[2]};
  for (int k = 0; k < 3; ++k) cert.evaluate(wall[k], d[k]);
  for (int k = 0; k < 3; ++k) ASSERT_EQ(d[k].size(), 1u) << k;
  EXPECT_LT(d[2][0].depth, cert.rotation_error(0, 0.08)) << "the depths alone cannot";
  EXPECT_TRUE(cert.axes_overlap_throughout(0, 0, wall, 3, 0.08, 0));
  EXPECT_TRUE(cert.certifies(wall, dp, 3, 0));
  EXPECT_TRUE(all_in_collision(checker, wall, 3, s, 60));
  // Turned both ways 0.03 at 0.03 off the centre line: each collides (the turned bar is
  // 2 sin 0.03 + t cos 0.03 wide), the unturned middle does not.
  const P3 turned[2] = {at(0.03, 0, 0.03), at(0.03, 0, -0.03)};
  for (int k = 0; k < 2; ++k) {
    cert.evaluate(turned[k], d[k]);
    ASSERT_EQ(d[k].size(), 1u) << k;
  }
  const double l[2] = {0.5, 0.5};
  EXPECT_FALSE(checker.in_collision(unlift(mix(turned, 2, l), s))) << "the setup needs a free middle";
  EXPECT_FALSE(cert.certifies(turned, dp, 2, 0));
  // The same two turned corners on one side of parallel form a wedge of the wall: certified.
  const P3 wedge[2] = {at(0.03, 0, 0.03), at(0.025, 0.02, 0.025)};
  for (int k = 0; k < 2; ++k) cert.evaluate(wedge[k], d[k]);
  EXPECT_TRUE(cert.certifies(wedge, dp, 2, 0));
  EXPECT_TRUE(all_in_collision(checker, wedge, 2, s, 600));
}

// Each second-order term of the separating axes, alone, refuses an edge whose corners collide
// around a free middle, and only one axis separates there (so no other term can refuse it).
// A diamond has diagonal normals only; the other shape is a big box.
TEST(SimplexCertificate, EachTermOfTheAxesRefusesAFreeMiddle) {
  auto diamond = [](Vec2 c, double r) {
    return piece({{c.x + r, c.y}, {c.x, c.y + r}, {c.x - r, c.y}, {c.x, c.y - r}});
  };
  auto refused = [](const CollisionChecker& checker, const P3 (&c)[2], double D) {
    const SimplexCertificate cert(checker, 1, 1e-12);
    SimplexCertificate::Depths d[2];
    for (int k = 0; k < 2; ++k) {
      cert.evaluate(c[k], d[k]);
      EXPECT_EQ(d[k].size(), 1u) << "corner " << k << " must collide";
    }
    const double l[2] = {0.5, 0.5};
    EXPECT_FALSE(checker.in_collision(unlift(mix(c, 2, l), 1))) << "the setup needs a free middle";
    EXPECT_FALSE(cert.axes_overlap_throughout(0, 0, c, 2, D, 0));
  };
  const double R = 5;
  {
    // The part witness's |p| D^2 / 8: a diamond R from the rotation centre turned +-0.2 at a
    // fixed translation, 0.05 inside the box x < 0 at both ends; the arc's middle is 0.1 to
    // the right of the chord, out of the box (the box's normal +x alone separates).
    const double dl = 0.2, c = 0.05;
    const CollisionChecker checker({diamond({R, 0}, 0.01)}, {piece({{-10, -10}, {0, -10}, {0, 10}, {-10, 10}})});
    const P3 e[2] = {{-c - R * std::cos(dl), 0, -dl}, {-c - R * std::cos(dl), 0, dl}};
    refused(checker, e, 2 * dl);
  }
  {
    // The gripper witness's U D^2 / 8: the part a box y < Y of its own frame, a gripper diamond
    // R from the rotation centre; the part turns +-0.2 at a fixed translation, the diamond
    // 0.04 inside at both ends and R (1 - cos 0.2) - 0.04 out of it in the middle (the part's
    // normal +y alone separates).
    const double dl = 0.2, c = 0.04, Y = R * std::cos(dl) + c;
    const CollisionChecker checker({piece({{-10, -10}, {10, -10}, {10, Y}, {-10, Y}})}, {diamond({0, 0}, 0.01)});
    // t = -(0, R): the diamond sits at R (sin theta, cos theta) in the part frame.
    const P3 e[2] = {{0, -R, -dl}, {0, -R, dl}};
    refused(checker, e, 2 * dl);
  }
  {
    // The gripper witness's T D / 2: the same part, turned only +-0.02 but translated 10 apart,
    // the diamond at (-+R, -c) in the part frame at the ends and at about (0, R sin 0.02 - c)
    // in the middle (0.06 out).
    const double dl = 0.02, c = 0.04;
    const CollisionChecker checker({piece({{-10, -10}, {10, -10}, {10, 0}, {-10, 0}})}, {diamond({0, 0}, 0.01)});
    auto pose = [&](double x, double th) {  // puts the gripper origin at (x, -c) of the part
      const Vec2 t = -1.0 * Vec2{x * std::cos(th) + c * std::sin(th), x * std::sin(th) - c * std::cos(th)};
      return P3{t.x, t.y, th};
    };
    const P3 e[2] = {pose(R, dl), pose(-R, -dl)};
    refused(checker, e, 2 * dl);
  }
}

// The separating-axes claim alone, on random thin bars against random thin plates at random
// small angles between them, corners spread across the walls: no certified edge or triangle
// has a free grid point, and both outcomes occur often.
TEST(SimplexCertificate, AxesClaimOnThinScenesHoldsNoFreePose) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int certified = 0, refused = 0;
  for (int scene = 0; scene < 30; ++scene) {
    const double t = 0.01 + 0.04 * std::fabs(u(rng)), L = 0.5 + std::fabs(u(rng));
    const Vec2 c{0.3 * u(rng), 0.1 * u(rng)};  // the bar off the rotation centre
    const std::vector<ConvexPiece> part = {
        piece({{c.x - L, c.y - t / 2}, {c.x + L, c.y - t / 2}, {c.x + L, c.y + t / 2}, {c.x - L, c.y + t / 2}})};
    const double a = 0.3 * u(rng), w = 0.01 + 0.04 * std::fabs(u(rng));
    const Vec2 dir{std::cos(a), std::sin(a)}, nrm{-std::sin(a), std::cos(a)};
    auto corner = [&](double along, double across) { return along * dir + across * nrm; };
    const std::vector<ConvexPiece> gripper = {piece({corner(-3, -w / 2), corner(3, -w / 2), corner(3, w / 2), corner(-3, w / 2)})};
    const CollisionChecker checker(part, gripper);
    const double s = 0.5 + 2 * std::fabs(u(rng));
    const SimplexCertificate cert(checker, s, 1e-9);
    for (int trial = 0; trial < 200; ++trial) {
      const int n = trial % 2 ? 3 : 2;
      P3 q[3];
      bool colliding = true;
      const double size = 0.005 + 0.1 * std::fabs(u(rng)), dth = 0.1 * std::fabs(u(rng));
      const double th0 = a + 0.05 * u(rng);
      const Vec2 base = corner(0.5 * u(rng), 0) - (Vec2{c.x * std::cos(th0) - c.y * std::sin(th0), c.x * std::sin(th0) + c.y * std::cos(th0)});
      for (int k = 0; k < n && colliding; ++k) {
        q[k] = {base.x + size * u(rng), base.y + size * u(rng), s * (th0 + dth * u(rng))};
        colliding = checker.in_collision(unlift(q[k], s));
      }
      if (!colliding) continue;
      double zmin = q[0][2], zmax = q[0][2];
      for (int k = 1; k < n; ++k) zmin = std::min(zmin, q[k][2]), zmax = std::max(zmax, q[k][2]);
      if (!cert.axes_overlap_throughout(0, 0, q, n, (zmax - zmin) / s * (1 + 1e-9), 0)) {
        ++refused;
        continue;
      }
      ++certified;
      ASSERT_TRUE(all_in_collision(checker, q, n, s, n == 3 ? 40 : 400))
          << "scene " << scene << " trial " << trial << ": a certified simplex has a free pose";
    }
  }
  EXPECT_GT(certified, 300);
  EXPECT_GT(refused, 200);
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
