// Acceptance test of the sampling stage's soundness (docs/design.md, "Sampling and the ball
// radius"): for kept samples of several non-convex parts and grippers, every pose inside a
// sample's lifted ball X = (x, y, s theta), |X' - X| <= radius, is in collision by the exact
// test CollisionChecker::in_collision. Both radius bounds ("support" and "rho") are covered;
// "rho" must equal docs/design.md's formula exactly. Also: kept poses collide, depth > 0, theta in
// [0, 2 pi), poses inside the recorded box (and nothing outside the box collides), and the
// attempt counts and acceptance rate are consistent.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "common/collision/collision_checker.h"
#include "common/geometry/shape_io.h"
#include "common/lift/lift.h"
#include "common/util/random.h"
#include "common/sampling/refined_sampling.h"
#include "stages/sample/sample_stage.h"
#include "support/sample_compare.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

struct Case {
  std::string name;
  std::string part, gripper;  // paths
  std::optional<Vec2> rotation_center;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const char* p : {"obj1", "obj4", "obj7"})
    for (const char* g : {"parallel_jaw_fig5", "barrett_fig5", "four_finger_disc_fig5_row2"})
      out.push_back({std::string(p) + "/" + g, test::data_path(std::string("parts/") + p + ".wkt"),
                     test::data_path(std::string("grippers/") + g + ".wkt"), std::nullopt});
  // The scene's part frame has its rotation centre at the origin (scene.toml).
  out.push_back({"ring-spinning", test::data_path("scenes/ring-spinning/part.wkt"),
                 test::data_path("scenes/ring-spinning/gripper.wkt"), Vec2{0, 0}});
  return out;
}

// The inputs exactly as run_sample_stage prepares them.
struct Prepared {
  PartFrame part;
  PreparedShape gripper;
};
Prepared prepare(const Case& c) {
  return {make_part_frame(read_shape_file(c.part), c.rotation_center),
          prepare_shape(read_shape_file(c.gripper))};
}

SampleStageOptions options_for(const Case& c, const std::string& bound, int64_t n, uint64_t seed) {
  SampleStageOptions o;
  o.part_file = c.part;
  o.gripper_file = c.gripper;
  o.rotation_center = c.rotation_center;
  o.samples = n;
  o.seed = seed;
  o.radius_bound = bound;
  return o;
}

// A point uniform in the unit ball of R^3.
std::array<double, 3> unit_ball(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  for (;;) {
    double a = g(rng), b = g(rng), c = g(rng);
    double n = std::sqrt(a * a + b * b + c * c);
    if (!(n > 0)) continue;
    double r = std::cbrt(u(rng));
    return {r * a / n, r * b / n, r * c / n};
  }
}
// A point uniform on the unit sphere.
std::array<double, 3> unit_sphere(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  for (;;) {
    double a = g(rng), b = g(rng), c = g(rng);
    double n = std::sqrt(a * a + b * b + c * c);
    if (n > 0) return {a / n, b / n, c / n};
  }
}

// Poses in each sample's lifted ball of radius scale * radius that are NOT in collision.
struct BallProbe {
  size_t probes = 0, free = 0, samples_with_free = 0;
  std::string examples;  // the first few free poses, for the failure message
};
BallProbe probe_balls(const CollisionChecker& checker, const SampleSet& s, double scale, int inside,
                      int surface, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double ts = s.params.theta_scale;
  BallProbe out;
  for (size_t i = 0; i < s.size(); ++i) {
    const std::array<double, 3> X = {s.x[i], s.y[i], ts * s.theta[i]};  // the lift
    const double r = scale * s.radius[i];
    bool any_free = false;
    for (int k = 0; k < inside + surface; ++k) {
      const std::array<double, 3> u = k < inside ? unit_ball(rng) : unit_sphere(rng);
      // Convert back with theta = z / s (any real angle: in_collision is 2 pi periodic).
      const Pose q{X[0] + r * u[0], X[1] + r * u[1], (X[2] + r * u[2]) / ts};
      ++out.probes;
      if (!checker.in_collision(q)) {
        if (out.free++ < 3) {
          char buf[400];
          std::snprintf(buf, sizeof buf,
                        "\n  sample %zu at (%.17g, %.17g, %.17g) depth %.6g radius %.6g: free "
                        "pose (%.17g, %.17g, %.17g)",
                        i, s.x[i], s.y[i], s.theta[i], s.depth[i], s.radius[i], q.x, q.y, q.theta);
          out.examples += buf;
        }
        any_free = true;
      }
    }
    out.samples_with_free += any_free;
  }
  return out;
}

void check_basic_invariants(const Case& c, const Prepared& p, const CollisionChecker& checker,
                            const SampleSet& s, int64_t n, uint64_t seed) {
  SCOPED_TRACE(c.name + " radius_bound=" + s.params.radius_bound);
  ASSERT_EQ(int64_t(s.size()), n);
  ASSERT_EQ(s.y.size(), s.size());
  ASSERT_EQ(s.theta.size(), s.size());
  ASSERT_EQ(s.depth.size(), s.size());
  ASSERT_EQ(s.radius.size(), s.size());
  ASSERT_EQ(s.attempt.size(), s.size());

  // The recorded box is the documented colliding-pose box and the parameters are resolved.
  const BBox want = colliding_pose_box(p.gripper.box, p.part.rho);
  EXPECT_EQ(s.box.xmin, want.xmin);
  EXPECT_EQ(s.box.ymin, want.ymin);
  EXPECT_EQ(s.box.xmax, want.xmax);
  EXPECT_EQ(s.box.ymax, want.ymax);
  EXPECT_EQ(s.geometry.rho, p.part.rho);
  EXPECT_GE(s.params.theta_scale, p.part.rho);
  EXPECT_LE(s.params.theta_scale, 1.5 * p.part.rho);
  EXPECT_EQ(s.params.seed, seed);
  EXPECT_EQ(s.params.samples, n);

  size_t bad_collision = 0, bad_depth = 0, bad_theta = 0, bad_box = 0, bad_radius = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const Pose q{s.x[i], s.y[i], s.theta[i]};
    if (!checker.in_collision(q)) ++bad_collision;
    if (!(s.depth[i] > 0) || !std::isfinite(s.depth[i])) ++bad_depth;
    if (!(s.theta[i] >= 0 && s.theta[i] < kTwoPi)) ++bad_theta;
    if (!(s.x[i] >= s.box.xmin && s.x[i] <= s.box.xmax && s.y[i] >= s.box.ymin &&
          s.y[i] <= s.box.ymax))
      ++bad_box;
    // Kept means a positive radius; the radius never exceeds nu (depth - eps) (every
    // rotation factor is <= 1) and never falls below docs/design.md's rho bound.
    const double rho_r =
        ball_radius(s.depth[i], s.geometry.rho, s.params.theta_scale, s.params.nu, s.params.eps);
    const double tol = 1e-12 * std::max(1.0, s.depth[i]);
    if (!(s.radius[i] > 0) || s.radius[i] > s.params.nu * (s.depth[i] - s.params.eps) + tol ||
        s.radius[i] < rho_r - tol)
      ++bad_radius;
    // The depth is the exact checker's penetration depth at the recorded pose.
    if (i % 16 == 0) {
      EXPECT_EQ(s.depth[i], checker.penetration_depth(q)) << "sample " << i;
    }
  }
  EXPECT_EQ(bad_collision, 0u) << "kept poses not in collision";
  EXPECT_EQ(bad_depth, 0u) << "kept poses with depth <= 0";
  EXPECT_EQ(bad_theta, 0u) << "theta outside [0, 2 pi)";
  EXPECT_EQ(bad_box, 0u) << "poses outside the recorded box";
  EXPECT_EQ(bad_radius, 0u) << "radius outside [rho bound, nu (depth - eps)]";

  // Attempts: strictly increasing indices, the last kept one is the last attempt made (the
  // run stops at the N-th kept sample), acceptance = kept / attempts.
  bool increasing = true;
  for (size_t i = 1; i < s.size(); ++i) increasing &= s.attempt[i] > s.attempt[i - 1];
  EXPECT_TRUE(increasing);
  EXPECT_GE(s.attempt.front(), 0);
  EXPECT_EQ(s.attempts, s.attempt.back() + 1);
  EXPECT_GE(s.attempts, int64_t(s.size()));
  EXPECT_DOUBLE_EQ(s.acceptance_rate, double(s.size()) / double(s.attempts));

  // The acceptance rate estimates the colliding fraction of the box: compare with an
  // independent Monte Carlo estimate (5 standard errors of both estimates).
  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> u(0, 1);
  const int m = 20000;
  int hits = 0;
  for (int k = 0; k < m; ++k) {
    const Pose q{s.box.xmin + (s.box.xmax - s.box.xmin) * u(rng),
                 s.box.ymin + (s.box.ymax - s.box.ymin) * u(rng), kTwoPi * u(rng)};
    hits += checker.in_collision(q);
  }
  const double f = double(hits) / m, a = s.acceptance_rate;
  const double se = std::sqrt(f * (1 - f) / m + a * (1 - a) / double(s.attempts));
  EXPECT_NEAR(a, f, 5 * se + 1e-3) << "acceptance " << a << " vs colliding fraction " << f;

  // Nothing outside the box collides: poses in a frame of width rho around it are all free.
  const double rho = p.part.rho;
  int outside_hits = 0;
  for (int k = 0; k < 4000; ++k) {
    const double t = u(rng), d = rho * u(rng) + 1e-9;
    const int side = k % 4;
    const double w = s.box.xmax - s.box.xmin, h = s.box.ymax - s.box.ymin;
    Pose q;
    if (side == 0) q = {s.box.xmin - d, s.box.ymin - rho + (h + 2 * rho) * t, 0};
    if (side == 1) q = {s.box.xmax + d, s.box.ymin - rho + (h + 2 * rho) * t, 0};
    if (side == 2) q = {s.box.xmin - rho + (w + 2 * rho) * t, s.box.ymin - d, 0};
    if (side == 3) q = {s.box.xmin - rho + (w + 2 * rho) * t, s.box.ymax + d, 0};
    q.theta = kTwoPi * u(rng);
    outside_hits += checker.in_collision(q);
  }
  EXPECT_EQ(outside_hits, 0) << "colliding poses outside the recorded box";
}

class SampleSoundness : public ::testing::TestWithParam<std::string> {};

TEST_P(SampleSoundness, BallsAreInCollision) {
  const std::string bound = GetParam();
  const int64_t n = 3000;
  uint64_t seed = bound == "rho" ? 101 : 11;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name + " radius_bound=" + bound);
    const Prepared p = prepare(c);
    const SampleStageOptions o = options_for(c, bound, n, ++seed);
    const SampleSet s = sample_poses(p.part, p.gripper, o);
    const CollisionChecker checker(p.part.shape.pieces, p.gripper.pieces, o.depth_backend);
    check_basic_invariants(c, p, checker, s, n, seed);
    if (::testing::Test::HasFatalFailure()) return;

    if (bound == "rho") {
      // docs/design.md: r = nu max(depth - eps, 0) / sqrt(1 + rho^2 / s^2), exactly.
      const double rho = s.geometry.rho, ts = s.params.theta_scale;
      size_t mismatches = 0;
      for (size_t i = 0; i < s.size(); ++i) {
        const double want = o.nu * std::max(s.depth[i] - s.params.eps, 0.0) /
                            std::sqrt(1.0 + rho * rho / (ts * ts));
        if (s.radius[i] != want) {
          if (mismatches++ < 5)
            ADD_FAILURE() << "sample " << i << ": radius " << s.radius[i] << " != " << want;
        }
      }
      EXPECT_EQ(mismatches, 0u);
    }

    // 32 poses uniform in each ball and 16 on its boundary sphere.
    const BallProbe b = probe_balls(checker, s, 1.0, 32, 16, seed);
    EXPECT_EQ(b.free, 0u) << b.free << " of " << b.probes << " poses inside " << s.size()
                          << " balls are collision-free (" << b.samples_with_free
                          << " unsound balls)" << b.examples;
  }
}

INSTANTIATE_TEST_SUITE_P(RadiusBound, SampleSoundness, ::testing::Values("support", "rho"),
                         [](const auto& info) { return info.param; });

// Refinement samples (common/sampling/refined_sampling.h) get the same sound balls wherever
// they are drawn: here near targets at the boundary of the collision space (small cubes around
// uniform samples, where balls are small and free poses close), with both radius rules. Also:
// every appended sample collides, the attempt indices continue the set's, the rounds are
// recorded, and a round with no targets draws uniformly.
TEST_P(SampleSoundness, RefinedBallsAreInCollision) {
  const std::string bound = GetParam();
  uint64_t seed = bound == "rho" ? 301 : 211;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name + " radius_bound=" + bound);
    const Prepared p = prepare(c);
    const SampleStageOptions o = options_for(c, bound, 600, ++seed);
    SampleSet s = sample_poses(p.part, p.gripper, o);
    const CollisionChecker checker(p.part.shape.pieces, p.gripper.pieces, o.depth_backend);
    std::vector<RefinementTarget> targets;
    for (size_t i = 0; i < s.size(); i += 7)
      targets.push_back({{s.x[i], s.y[i], s.params.theta_scale * s.theta[i]},
                         2.0 * s.radius[i] + 1e-3 * p.part.rho});
    const size_t before = s.size();
    const int64_t before_attempts = s.attempts;
    sample_near_targets(p.part, p.gripper, targets, 1, 1500, 6000, s);
    sample_near_targets(p.part, p.gripper, {}, 2, 200, 0, s);
    ASSERT_EQ(s.size(), before + 1700);
    ASSERT_EQ(s.round.size(), s.size());
    EXPECT_EQ(s.round[before - 1], 0);
    EXPECT_EQ(s.round[before], 1);
    EXPECT_EQ(s.round.back(), 2);
    EXPECT_GT(s.attempts, before_attempts + 1700);
    for (size_t i = 1; i < s.size(); ++i) ASSERT_LT(s.attempt[i - 1], s.attempt[i]);
    EXPECT_LT(s.attempt.back(), s.attempts);
    // Refinement samples only: probe their balls.
    SampleSet refined = s;
    for (auto* v : {&refined.x, &refined.y, &refined.theta, &refined.depth, &refined.radius})
      v->erase(v->begin(), v->begin() + long(before));
    for (size_t i = 0; i < refined.x.size(); ++i) {
      ASSERT_TRUE(checker.in_collision({refined.x[i], refined.y[i], refined.theta[i]}));
      ASSERT_GE(refined.theta[i], 0);
      ASSERT_LT(refined.theta[i], kTwoPi);
    }
    refined.attempt.assign(refined.x.size(), 0);
    refined.round.assign(refined.x.size(), 1);
    const BallProbe b = probe_balls(checker, refined, 1.0, 32, 16, seed);
    EXPECT_EQ(b.free, 0u) << b.free << " of " << b.probes << " poses inside " << refined.x.size()
                          << " refined balls are collision-free" << b.examples;
  }
}

// The same probe finds overstated balls: the check above is not vacuous.
TEST(SampleSoundnessProbe, DetectsOverstatedRadii) {
  const Case c = cases()[0];  // obj1 in the parallel jaw
  const Prepared p = prepare(c);
  const SampleSet s = sample_poses(p.part, p.gripper, options_for(c, "support", 2500, 5));
  const CollisionChecker checker(p.part.shape.pieces, p.gripper.pieces, "exact");
  // A ball of radius "depth" without the rotation factor and margins, grown 3 times.
  SampleSet over = s;
  for (size_t i = 0; i < over.size(); ++i) over.radius[i] = 3 * s.depth[i];
  const BallProbe b = probe_balls(checker, over, 1.0, 24, 8, 5);
  EXPECT_GT(b.samples_with_free, 0u);
}

// The kept samples are exactly the first N attempts with a positive radius: no colliding
// attempt with a positive radius was skipped. The pose of attempt a is drawn from the
// counter-based generator (seed, a) as documented in sample_stage.cpp.
TEST(SampleSoundnessProbe, KeptAreTheFirstPositiveRadiusAttempts) {
  for (const std::string bound : {"support", "rho"}) {
    SCOPED_TRACE(bound);
    const Case c = cases()[4];  // obj4 in the barrett hand
    const Prepared p = prepare(c);
    const SampleStageOptions o = options_for(c, bound, 3000, 77);
    const SampleSet s = sample_poses(p.part, p.gripper, o);
    const CollisionChecker checker(p.part.shape.pieces, p.gripper.pieces, "exact");
    const CounterRandom rng(o.seed);
    const BBox& box = s.box;
    const std::set<int64_t> kept(s.attempt.begin(), s.attempt.end());
    size_t missed = 0, spurious = 0, idx = 0;
    for (int64_t a = 0; a < s.attempts; ++a) {
      const Pose q{box.xmin + (box.xmax - box.xmin) * rng.uniform(a, 0),
                   box.ymin + (box.ymax - box.ymin) * rng.uniform(a, 1),
                   kTwoPi * rng.uniform(a, 2)};
      double r;
      if (bound == "support")
        r = o.nu *
            checker.depth_and_clearance(q, s.params.theta_scale, s.params.eps, true).clearance;
      else
        r = ball_radius(checker.penetration_depth(q), s.geometry.rho, s.params.theta_scale, o.nu,
                        s.params.eps);
      const bool is_kept = kept.count(a) > 0;
      if (r > 0 && !is_kept) ++missed;
      if (!(r > 0) && is_kept) ++spurious;
      if (is_kept) {
        ASSERT_LT(idx, s.size());
        EXPECT_EQ(s.x[idx], q.x);
        EXPECT_EQ(s.y[idx], q.y);
        EXPECT_EQ(s.theta[idx], q.theta);
        EXPECT_EQ(s.radius[idx], r);
        ++idx;
      }
    }
    EXPECT_EQ(missed, 0u);
    EXPECT_EQ(spurious, 0u);
    EXPECT_EQ(idx, s.size());
  }
}

// The per-piece rotation bound lambda_i of the "support" radius must bound how fast the
// piece's support function h(phi) = max_v v . n(phi) changes under rotation about the part
// origin: |dh/dtheta| = |v* . n'(phi)| for the support vertex v*. Checked against a dense scan
// of directions, for every piece of the parts and every cyclic order of its vertices (the
// bound must not depend on which vertex a piece starts with).
TEST(SampleSoundnessProbe, RotationBoundCoversSupportDerivative) {
  const std::vector<Case> all = cases();
  size_t checked = 0, failures = 0;
  for (size_t ci : {size_t(0), size_t(3), size_t(6), size_t(9)}) {
    const Prepared p = prepare(all[ci]);
    for (size_t pi = 0; pi < p.part.shape.pieces.size(); ++pi) {
      const std::vector<Vec2>& v = p.part.shape.pieces[pi].vertices;
      double brute = 0;
      const int m = 20000;
      for (int k = 0; k < m; ++k) {
        const double phi = kTwoPi * k / m, ux = std::cos(phi), uy = std::sin(phi);
        size_t best = 0;
        for (size_t j = 1; j < v.size(); ++j)
          if (v[j].x * ux + v[j].y * uy > v[best].x * ux + v[best].y * uy) best = j;
        brute = std::max(brute, std::fabs(-v[best].y * ux + v[best].x * uy));
      }
      for (size_t start = 0; start < v.size(); ++start) {
        ConvexPiece rotated;
        for (size_t j = 0; j < v.size(); ++j) rotated.vertices.push_back(v[(start + j) % v.size()]);
        rotated.box = p.part.shape.pieces[pi].box;
        const CollisionChecker one({rotated}, p.gripper.pieces);
        ++checked;
        const double lambda = one.rotation_lipschitz()[0];
        if (!(lambda >= brute * (1 - 1e-9)) && failures++ < 5)
          ADD_FAILURE() << all[ci].name << " piece " << pi << " starting at vertex " << start
                        << ": lambda " << lambda << " < " << brute;
      }
    }
  }
  EXPECT_EQ(failures, 0u) << "of " << checked << " (piece, starting vertex) pairs";
  EXPECT_GT(checked, 30u);
}

// Reproducibility within one process: the same options give the same samples however many
// times the stage runs and whatever the process did before (another part read and sampled).
TEST(SampleSoundnessProbe, SameOptionsSameSamplesWithinAProcess) {
  const std::vector<Case> all = cases();
  const SampleStageOptions o = options_for(all[3], "support", 1500, 21);  // obj4, parallel jaw
  // The convex pieces the stage samples with are a function of the file: preparing the same
  // shape again, after other shapes, gives the same pieces.
  auto pieces_of = [](const std::string& file) {
    std::vector<std::vector<double>> out;
    for (const ConvexPiece& c : prepare_shape(read_shape_file(file)).pieces) {
      out.emplace_back();
      for (const Vec2& v : c.vertices) out.back().insert(out.back().end(), {v.x, v.y});
    }
    return out;
  };
  // The heap is stirred between runs (blocks of assorted sizes held while decomposing), so
  // anything that depends on where the allocator puts things shows up.
  std::mt19937_64 stir_rng(3);
  size_t differ = 0, runs = 0;
  for (size_t ci : {size_t(0), size_t(3), size_t(6), size_t(9)}) {
    const auto want = pieces_of(all[ci].part);
    for (int trial = 0; trial < 12; ++trial) {
      std::vector<std::vector<char>> held;
      for (int k = 0; k < trial * 7; ++k) held.emplace_back(16 + stir_rng() % 3000);
      (void)pieces_of(all[trial % all.size()].gripper);
      ++runs;
      if (pieces_of(all[ci].part) != want && differ++ < 3)
        ADD_FAILURE() << all[ci].part << " decomposes differently in trial " << trial;
    }
  }
  EXPECT_EQ(differ, 0u) << "of " << runs << " repeated decompositions";
  const SampleSet first = run_sample_stage(o);
  for (size_t other : {size_t(0), size_t(3), size_t(7)}) {
    SCOPED_TRACE("after sampling " + all[other].name);
    (void)run_sample_stage(options_for(all[other], "support", 200, 1));
    const SampleSet again = run_sample_stage(o);
    test::expect_same_sample_arrays(first, again);
  }
}

// run_sample_stage (the executable's library entry point) gives the same samples as
// sample_poses on the prepared inputs, plus the file digests.
TEST(SampleSoundnessProbe, RunSampleStageMatchesKernel) {
  const Case c = cases()[8];  // obj7 in the four-finger hand
  const Prepared p = prepare(c);
  const SampleStageOptions o = options_for(c, "support", 1000, 3);
  const SampleSet a = sample_poses(p.part, p.gripper, o);
  const SampleSet b = run_sample_stage(o);
  test::expect_same_sample_arrays(a, b);
  EXPECT_EQ(a.attempts, b.attempts);
  EXPECT_EQ(b.geometry.part_file_sha256.size(), 64u);
  EXPECT_EQ(b.geometry.gripper_file_sha256.size(), 64u);
}

}  // namespace
}  // namespace ebcs
