// Escape carving (common/cages/escape_carving.h) on real scenes: every raised value stays at or
// below the potential of every collision-free pose of its simplex (dense points, each tested
// with the exact checker), the order stays a filtration, the best cage's escape energy rises
// and is the same for one and two threads, no carving leaves the filtration as it was, and
// the filtration file records what carving did (and its content hash depends on it). On a
// scene with unsealed walls of Z, the simplex certificate and the cutting of ways out make
// simplices +inf that balls alone do not, raise the best energy, and hide no free pose; on one
// whose component is glued across walls, so do the ways in.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "common/cages/cages.h"
#include "common/cages/centroid_tests.h"
#include "common/cages/escape_carving.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/lift/lift.h"
#include "common/persistence/persistence.h"
#include "stages/filtration/filtration_stage.h"
#include "stages/persistence/persistence_stage.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"
#include "support/sampled_scene.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

using P3 = std::array<double, 3>;

using Scene = test::SampledScene;

Scene make_scene(const char* part, const char* gripper, int64_t samples) {
  return test::sampled_scene(part, gripper, samples, 3);
}

// obj2 in the parallel jaw at 6000 samples: its best cage's passage is carved (measured).
const Scene& jaw_scene() {
  static const Scene s = make_scene("parts/obj2.wkt", "grippers/parallel_jaw_fig5.wkt", 6000);
  return s;
}

double best_energy(const Scene& s, const Filtration& f) {
  const PersistenceResult r = union_find_persistence(s.complex.complex, f);
  CageOptions co;
  co.descend = false;
  const DirectionCages d = extract_cages(s.complex.complex, f, r, *s.checker, co);
  return d.cages.empty() ? -std::numeric_limits<double>::infinity() : d.cages[0].escape_energy;
}

P3 vertex(const Complex& c, int32_t v, int shift) { return shifted_vertex_position(c, v, shift); }

// Points of the simplex (barycentric grid, n steps per side) that are collision-free: each
// must have a potential at or above the simplex's value.
void expect_free_points_not_below(const Scene& s, const std::array<double, 2>& g, int dim,
                                  size_t i, double value, int n, int& free_points) {
  const Complex& c = s.complex.complex;
  // Corners: an edge's third corner is its first, so one formula serves both.
  P3 v0, v1, v2;
  if (dim == 1) {
    v0 = vertex(c, c.edges[i][0], c.edge_shift[i][0]);
    v1 = vertex(c, c.edges[i][1], c.edge_shift[i][1]);
    v2 = v0;
  } else {
    v0 = vertex(c, c.triangles[i][0], c.triangle_shift[i][0]);
    v1 = vertex(c, c.triangles[i][1], c.triangle_shift[i][1]);
    v2 = vertex(c, c.triangles[i][2], c.triangle_shift[i][2]);
  }
  const int bmax = dim == 2 ? n : 0;
  for (int a = 0; a <= n; ++a)
    for (int b = 0; b <= bmax - (dim == 2 ? a : 0); ++b) {
      const double l1 = double(a) / n, l2 = double(b) / n;
      const P3 p = {v0[0] + l1 * (v1[0] - v0[0]) + l2 * (v2[0] - v0[0]),
                    v0[1] + l1 * (v1[1] - v0[1]) + l2 * (v2[1] - v0[1]),
                    v0[2] + l1 * (v1[2] - v0[2]) + l2 * (v2[2] - v0[2])};
      if (s.checker->in_collision(unlift(p, c.theta_scale))) continue;
      ++free_points;
      const double pot = g[0] * p[0] + g[1] * p[1];
      EXPECT_LE(value, pot + 1e-9 * (1 + std::fabs(pot)))
          << (dim == 1 ? "edge " : "triangle ") << i << " at (" << l1 << ", " << l2 << ")";
    }
}

// obj4 in the Barrett hand at 20,000 samples: walls of Z that the samples' balls do not seal;
// the simplex certificate and the cutting of ways out do (measured: the best energy rises by
// 9%, 3.29 -> 3.59).
const Scene& thin_wall_scene() {
  static const Scene s = make_scene("parts/obj4.wkt", "grippers/barrett_fig5.wkt", 20000);
  return s;
}

void expect_raised_values_below_free_poses(const Scene& s, const CarveOptions& o) {
  const Complex& c = s.complex.complex;
  for (const double angle : {90.0, 75.0}) {
    const Filtration before = make_filtration(c, angle, 1.0);
    Filtration after = before;
    const CarveReport r = carve_escape_passages(c, after, *s.checker, s.rule, o);
    EXPECT_GT(r.cages, 0);
    EXPECT_GT(r.simplices, 0) << "nothing was carved at " << angle << " deg";
    EXPECT_GT(r.balls, 0);
    EXPECT_GE(r.evaluations, r.balls);
    const auto g = potential_gradient(angle, 1.0);
    int raised = 0, free_points = 0;
    for (int dim = 0; dim < 4; ++dim)
      for (size_t i = 0; i < before.value[dim].size(); ++i) {
        const double was = before.value[dim][i], now = after.value[dim][i];
        ASSERT_GE(now, was) << "carving lowered simplex " << dim << "/" << i;
        if (now == was) continue;
        ASSERT_TRUE(dim == 1 || dim == 2) << "carving raised a vertex or tetrahedron";
        ++raised;
        expect_free_points_not_below(s, g, dim, i, now, dim == 1 ? 400 : 40, free_points);
      }
    EXPECT_EQ(raised > 0, r.simplices > 0);
    EXPECT_GT(free_points, 0) << "no free pose tested: the check proves nothing";
    // Still a filtration of this complex: values non-increasing along the order, faces first.
    EXPECT_NO_THROW(check_filtration_matches("carved", 0, after, c));
    Filtration resorted = after;
    sort_filtration(resorted);
    EXPECT_EQ(resorted.order, after.order);
  }
}

TEST(EscapeCarving, RaisedValuesNeverExceedAFreePoseOfTheSimplex) {
  expect_raised_values_below_free_poses(jaw_scene(), CarveOptions());
}

// Carving at 90 degrees with the default options and with `without` (a step turned off), from
// the same filtration, after checking that the defaults hide no free pose.
struct WithAndWithout {
  Filtration plain, with, without;
  CarveReport r, r0;
};
WithAndWithout carve_with_and_without(const Scene& s, const CarveOptions& without) {
  expect_raised_values_below_free_poses(s, CarveOptions());
  const Complex& c = s.complex.complex;
  WithAndWithout w;
  w.plain = make_filtration(c, 90, 1.0);
  w.with = w.without = w.plain;
  w.r = carve_escape_passages(c, w.with, *s.checker, s.rule);
  w.r0 = carve_escape_passages(c, w.without, *s.checker, s.rule, without);
  return w;
}

TEST(EscapeCarving, CertifiedWallsNeverHideAFreePose) {
  const Scene& s = thin_wall_scene();
  CarveOptions balls_only;
  balls_only.certify = false;
  balls_only.ways_per_region = 0;
  balls_only.ways_in_per_restart = 0;
  const WithAndWithout w = carve_with_and_without(s, balls_only);
  const Filtration &with = w.with, &without = w.without;
  EXPECT_GT(w.r.certificate_evaluations, 0);
  int64_t certified = 0;  // edges and triangles that only the certificate made +inf
  for (int dim = 1; dim <= 2; ++dim)
    for (size_t i = 0; i < with.value[dim].size(); ++i)
      certified += with.value[dim][i] == kFullyCovered && without.value[dim][i] != kFullyCovered;
  EXPECT_GT(certified, 0);
  const double e0 = best_energy(s, without), e1 = best_energy(s, with);
  EXPECT_GT(e1, 1.03 * e0) << "the certificate and the ways did not raise the best energy";
}

// obj5 in the Zymark at 10,000 samples: the best cage's component is glued, across walls of Z
// inside it, to free space that leads out below the true level; the ways in cut it (measured:
// the best energy rises by 10%, 0.898 -> 0.991 of the reference).
const Scene& glued_scene() {
  static const Scene s = make_scene("parts/obj5.wkt", "grippers/zymark_fig5.wkt", 10000);
  return s;
}

TEST(EscapeCarving, WaysInCutWallsInsideTheComponentAndHideNoFreePose) {
  const Scene& s = glued_scene();
  CarveOptions no_ways_in;
  no_ways_in.restarts_per_cage = 0;
  const WithAndWithout w = carve_with_and_without(s, no_ways_in);
  EXPECT_GT(w.r.way_tetrahedra, w.r0.way_tetrahedra);
  EXPECT_GT(w.r.restarts, 0);
  EXPECT_EQ(w.r0.restarts, 0);
  const double e0 = best_energy(s, w.without), e1 = best_energy(s, w.with);
  EXPECT_GT(e1, 1.05 * e0) << "the ways in did not raise the best energy";
  // The restarts stay within their limit.
  CarveOptions one_restart;
  one_restart.restarts_per_cage = 1;
  Filtration once = w.plain;
  const CarveReport r1 =
      carve_escape_passages(s.complex.complex, once, *s.checker, s.rule, one_restart);
  EXPECT_LE(r1.restarts, r1.cages);
  EXPECT_GE(w.r.restarts, r1.restarts);
}

TEST(EscapeCarving, RaisesTheBestEscapeEnergyTheSameForOneAndTwoThreads) {
  const Scene& s = jaw_scene();
  const Complex& c = s.complex.complex;
  const Filtration plain = make_filtration(c, 90, 1.0);
  Filtration one = plain, two = plain;
  CarveReport r1, r2;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    r1 = carve_escape_passages(c, one, *s.checker, s.rule);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    r2 = carve_escape_passages(c, two, *s.checker, s.rule);
  }
  for (int dim = 0; dim < 4; ++dim) EXPECT_EQ(one.value[dim], two.value[dim]);
  EXPECT_EQ(one.order, two.order);
  EXPECT_EQ(r1.balls, r2.balls);
  EXPECT_EQ(r1.evaluations, r2.evaluations);
  const double e0 = best_energy(s, plain), e1 = best_energy(s, one);
  EXPECT_GT(e1, e0) << "carving did not raise the best cage's escape energy";
}

TEST(EscapeCarving, NoCagesAskedLeavesTheFiltrationAsItWas) {
  const Scene& s = jaw_scene();
  const Filtration plain = make_filtration(s.complex.complex, 90, 1.0);
  Filtration f = plain;
  CarveOptions o;
  o.cages = 0;
  const CarveReport r = carve_escape_passages(s.complex.complex, f, *s.checker, s.rule, o);
  EXPECT_EQ(r.cages, 0);
  for (int dim = 0; dim < 4; ++dim) EXPECT_EQ(f.value[dim], plain.value[dim]);
  EXPECT_EQ(f.order, plain.order);
}

TEST(EscapeCarving, TheFiltrationFileRecordsItAndItsHashDependsOnIt) {
  const Scene& s = jaw_scene();
  test::TempDir dir;
  FiltrationStageOptions o;
  const FiltrationFile carved = run_filtration_stage(s.complex, o);
  ASSERT_EQ(carved.carved.size(), 1u);
  EXPECT_EQ(carved.carve_cages, kDefaultCarveCages);
  EXPECT_GT(carved.carved[0].simplices, 0);
  o.carve_cages = 0;
  const FiltrationFile plain = run_filtration_stage(s.complex, o);
  EXPECT_TRUE(plain.carved.empty());
  EXPECT_NE(plain.directions[0].value[2], carved.directions[0].value[2]);

  const std::string p = dir.path() + "/carved.h5", q = dir.path() + "/plain.h5";
  write_filtration(p, carved);
  write_filtration(q, plain);
  const FiltrationFile rp = read_filtration(p), rq = read_filtration(q);
  EXPECT_EQ(rp.carve_cages, kDefaultCarveCages);
  ASSERT_EQ(rp.carved.size(), 1u);
  EXPECT_EQ(rp.carved[0].simplices, carved.carved[0].simplices);
  EXPECT_EQ(rp.carved[0].balls, carved.carved[0].balls);
  EXPECT_EQ(rp.carved[0].evaluations, carved.carved[0].evaluations);
  EXPECT_EQ(rp.carved[0].certificate_evaluations, carved.carved[0].certificate_evaluations);
  EXPECT_EQ(rq.carve_cages, 0);
  EXPECT_TRUE(rq.carved.empty());
  const std::string h = complex_content_sha256(s.complex);
  EXPECT_NE(filtration_content_sha256(h, {90}, 1.0, 0), filtration_content_sha256(h, {90}, 1.0, 3));
  EXPECT_NE(filtration_content_sha256(h, {90}, 1.0, 1), filtration_content_sha256(h, {90}, 1.0, 3));

  // The persistence stage's cages name the carved filtration's hash.
  const CagesFile cages = run_persistence_stage(s.complex, p, {});
  EXPECT_EQ(cages.filtration_content_sha256,
            filtration_content_sha256(h, {90}, 1.0, kDefaultCarveCages));
}

TEST(EscapeCarving, WaySearchesStayWithinTheirBudget) {
  const Scene& s = thin_wall_scene();
  const Complex& c = s.complex.complex;
  const Filtration plain = make_filtration(c, 90, 1.0);
  Filtration full = plain, capped = plain, none = plain;
  const CarveReport rf = carve_escape_passages(c, full, *s.checker, s.rule);
  EXPECT_GT(rf.way_tetrahedra, 2000) << "the scene no longer searches for ways: pick another";
  CarveOptions o;
  o.way_tetrahedra_per_cage = 500;
  const CarveReport rc = carve_escape_passages(c, capped, *s.checker, s.rule, o);
  EXPECT_LE(rc.way_tetrahedra, rc.cages * o.way_tetrahedra_per_cage);
  // No budget at all: as if no way (out or in) were cut.
  o.way_tetrahedra_per_cage = 0;
  CarveOptions no_ways;
  no_ways.ways_per_region = 0;
  no_ways.ways_in_per_restart = 0;
  Filtration zero = plain;
  const CarveReport rz = carve_escape_passages(c, zero, *s.checker, s.rule, o);
  carve_escape_passages(c, none, *s.checker, s.rule, no_ways);
  EXPECT_EQ(rz.way_tetrahedra, 0);
  for (int dim = 0; dim < 4; ++dim) EXPECT_EQ(zero.value[dim], none.value[dim]);
}

// The centroid tests shared by carving, the cages and the directions of one complex
// (common/cages/centroid_tests.h), with the segments bisected from free centroids, change no
// result: each direction's carved values and cages (their poses to the bit) are those of a
// run that tests its own, and a direction asked again tests nothing new.
TEST(CentroidTests, SharedByDirectionsChangeNoCage) {
  const Scene& s = jaw_scene();
  const Complex& c = s.complex.complex;
  const CentroidTests shared(c, *s.checker);
  CageOptions co;
  co.descend = false;
  int64_t after_first = 0;
  for (const double angle : {90.0, 45.0, 135.0}) {
    Filtration own = make_filtration(c, angle, 1.0), with = own;
    carve_escape_passages(c, own, *s.checker, s.rule);
    CarveOptions o;
    o.centroid_tests = &shared;
    carve_escape_passages(c, with, *s.checker, s.rule, o);
    for (int dim = 0; dim < 4; ++dim) ASSERT_EQ(own.value[dim], with.value[dim]) << angle;
    ASSERT_EQ(own.order, with.order);
    const PersistenceResult r = union_find_persistence(c, own, PersistencePairs::kPositive);
    const DirectionCages a = extract_cages(c, own, r, *s.checker, co);
    CageOptions sharing = co;
    sharing.centroid_tests = &shared;
    const DirectionCages b = extract_cages(c, with, r, *s.checker, sharing);
    ASSERT_EQ(a.status, b.status) << angle;
    ASSERT_EQ(a.cages.size(), b.cages.size());
    for (size_t k = 0; k < a.cages.size(); ++k) {
      EXPECT_EQ(a.cages[k].tetrahedron, b.cages[k].tetrahedron);
      EXPECT_EQ(a.cages[k].escape_energy, b.cages[k].escape_energy);
      EXPECT_EQ(a.cages[k].paper_energy, b.cages[k].paper_energy);
      EXPECT_EQ(a.cages[k].potential, b.cages[k].potential);
      EXPECT_EQ(a.cages[k].pose.x, b.cages[k].pose.x);
      EXPECT_EQ(a.cages[k].pose.y, b.cages[k].pose.y);
      EXPECT_EQ(a.cages[k].pose.theta, b.cages[k].pose.theta);
    }
    // Found on a segment from the centroid (the pose below it), kept or not.
    size_t off_centroid = 0;
    for (const Cage& cg : b.cages)
      off_centroid += !(cg.pose.x == tetrahedron_centroid_pose(c, cg.tetrahedron).x);
    if (angle == 90) EXPECT_GT(off_centroid, 0u);
    if (angle == 90) after_first = shared.tests();
    // Asked again, the same direction's cages need no test.
    const int64_t before = shared.tests();
    extract_cages(c, with, r, *s.checker, sharing);
    EXPECT_EQ(shared.tests(), before);
  }
  EXPECT_GT(after_first, 0);
  // Every answer kept is the checker's.
  for (size_t t = 0; t < c.num_tetrahedra(); t += 97) {
    const Pose q = tetrahedron_centroid_pose(c, int32_t(t));
    EXPECT_EQ(shared.in_collision(int32_t(t), q), s.checker->in_collision(q)) << t;
  }
  EXPECT_THROW(shared.in_collision(int32_t(c.num_tetrahedra()), Pose{}), std::invalid_argument);
  EXPECT_THROW(shared.segment(int32_t(c.num_tetrahedra()), 0), std::invalid_argument);
  EXPECT_THROW(shared.segment(0, 4), std::invalid_argument);
  EXPECT_THROW(shared.keep_segment(0, 0, {1024, false}), std::invalid_argument);
}

TEST(EscapeCarving, RefusesANegativeCount) {
  const Scene& s = jaw_scene();
  FiltrationStageOptions o;
  o.carve_cages = -1;
  EXPECT_THROW(run_filtration_stage(s.complex, o), std::invalid_argument);
}

// best_cages is the prefix of extract_cages' listing that carving walks: the first `count`
// cages with a finite escape level and an energy above the threshold, found without every
// void's pose. Several scenes, directions, counts and thresholds (0 and one that only the
// best cages pass).
TEST(BestCages, ArePrefixOfTheListing) {
  int compared = 0, nonempty = 0;
  for (const Scene* s : {&jaw_scene(), &thin_wall_scene(), &glued_scene()}) {
    const Complex& c = s->complex.complex;
    for (const double angle : {90.0, 60.0, 135.0}) {
      const Filtration f = make_filtration(c, angle, 1.0);
      const PersistenceResult r = union_find_persistence(c, f, PersistencePairs::kPositive);
      // What carving ranks from: the sweep stopped before the +inf simplices.
      const PersistenceResult finite = union_find_persistence(c, f, PersistencePairs::kFiniteBirth);
      CageOptions co;
      co.min_energy = -std::numeric_limits<double>::infinity();
      co.descend = false;
      const DirectionCages all = extract_cages(c, f, r, *s->checker, co);
      const double top = all.cages.empty() ? 0.0 : all.cages.front().escape_energy;
      for (const double above : {0.0, rounding_tolerance(f), std::isfinite(top) ? 0.5 * top : 1.0}) {
        for (const size_t count : {size_t(1), size_t(3), size_t(10), size_t(40), size_t(200)}) {
          std::vector<Cage> expected;
          for (const Cage& cg : all.cages)
            if (expected.size() < count && std::isfinite(cg.escape_level) &&
                cg.escape_energy > above)
              expected.push_back(cg);
          const std::vector<Cage> got = best_cages(c, f, r, *s->checker, co, count, above);
          ASSERT_EQ(got.size(), expected.size()) << angle << " " << above << " " << count;
          for (size_t k = 0; k < got.size(); ++k) {
            EXPECT_EQ(got[k].pair, expected[k].pair);
            EXPECT_EQ(got[k].tetrahedron, expected[k].tetrahedron);
            EXPECT_EQ(got[k].escape_energy, expected[k].escape_energy);
            EXPECT_EQ(got[k].escape_event, expected[k].escape_event);
          }
          // The same cages (a pair's index is among the finite-birth pairs there).
          const std::vector<Cage> from_finite =
              best_cages(c, f, finite, *s->checker, co, count, above);
          ASSERT_EQ(from_finite.size(), got.size());
          for (size_t k = 0; k < got.size(); ++k) {
            EXPECT_EQ(from_finite[k].tetrahedron, got[k].tetrahedron);
            EXPECT_EQ(from_finite[k].escape_energy, got[k].escape_energy);
            EXPECT_EQ(from_finite[k].escape_event, got[k].escape_event);
            EXPECT_EQ(from_finite[k].pose.theta, got[k].pose.theta);
          }
          ++compared;
          nonempty += !got.empty();
        }
      }
    }
  }
  EXPECT_EQ(compared, 135);
  EXPECT_GT(nonempty, 50);
  CageOptions push;
  push.push_reachability = true;
  const Scene& s = jaw_scene();
  const Filtration f = make_filtration(s.complex.complex, 90, 1.0);
  const PersistenceResult r = union_find_persistence(s.complex.complex, f);
  EXPECT_THROW(best_cages(s.complex.complex, f, r, *s.checker, push, 3, 0), std::invalid_argument);
}

}  // namespace
}  // namespace ebcs
