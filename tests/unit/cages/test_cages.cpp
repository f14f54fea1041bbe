// common/cages on small synthetic complexes (grid triangulations whose A is a full
// subcomplex on marked vertices, tests/support/synthetic_complex.h): one cage per escape
// event, the best pose of each group, complete cages grouped by component, pushing prefers a
// reachable member, and the compact diagram through write_cages / read_cages.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "common/cages/cages.h"
#include "common/collision/collision_checker.h"
#include "common/io/cages_file.h"
#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"
#include "support/synthetic_complex.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ConvexPiece rect(double x0, double y0, double x1, double y1) {
  ConvexPiece p;
  p.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  p.box = {x0, y0, x1, y1};
  return p;
}

// A tiny part and a gripper far from the grid, plus optional blockers: every grid pose is
// free; blockers only matter to the push corridor.
CollisionChecker make_checker(std::vector<ConvexPiece> blockers = {}) {
  std::vector<ConvexPiece> gripper = {rect(1000, 1000, 1001, 1001)};
  for (auto& b : blockers) gripper.push_back(b);
  return CollisionChecker({rect(-0.05, -0.05, 0.05, 0.05)}, gripper);
}

// The grid {0..n-1}^3 with A = the full subcomplex on the vertices `wall(i, j, k)` marks
// (x = i, y = j, z = k); potentials along y (P = y under gravity at 90 degrees, F = 1).
Complex grid_scene(int n, const std::function<bool(int, int, int)>& wall) {
  Complex c = test::complex_from_points(test::grid_points(n, 1.0));
  std::vector<uint8_t> marked(c.num_vertices());
  for (size_t v = 0; v < marked.size(); ++v) {
    const int i = int(v) / (n * n), j = (int(v) / n) % n, k = int(v) % n;
    marked[v] = wall(i, j, k);
  }
  test::set_alpha_full_subcomplex(c, marked);
  c.theta_scale = 1;
  c.period = 2 * M_PI;  // not periodic (all shifts 0); only unlift reads theta_scale
  return c;
}

// A cup: walls x = x0, x1, z = z0, z1 and the floor y = y0, up to the rim y = y1, open on top.
bool cup_wall(int i, int j, int k, int x0, int x1, int y0, int y1, int z0, int z1) {
  if (i < x0 || i > x1 || j < y0 || j > y1 || k < z0 || k > z1) return false;
  return i == x0 || i == x1 || k == z0 || k == z1 || j == y0;
}

// A closed box shell.
bool shell_wall(int i, int j, int k, int x0, int x1, int y0, int y1, int z0, int z1) {
  if (i < x0 || i > x1 || j < y0 || j > y1 || k < z0 || k > z1) return false;
  return i == x0 || i == x1 || j == y0 || j == y1 || k == z0 || k == z1;
}

struct SceneRun {
  PersistenceResult persistence;
  DirectionCages cages;
};

SceneRun run(const Complex& c, double angle, const CollisionChecker& checker, bool push = false) {
  const Filtration f = make_filtration(c, angle, 1.0);
  SceneRun r;
  r.persistence = union_find_persistence(c, f);
  CageOptions o;
  o.push_reachability = push;
  // These scenes' walls live in A only (the checker sees no gripper near them), so a descent
  // checked against the checker would walk through them: the poses stay where the voids are.
  o.descend = false;
  r.cages = extract_cages(c, f, r.persistence, checker, o);
  return r;
}

size_t count_status(const DirectionCages& d, PairStatus s) {
  return size_t(std::count(d.status.begin(), d.status.end(), s));
}

// What every DirectionCages must satisfy.
void check_invariants(const SceneRun& r) {
  const DirectionCages& d = r.cages;
  // Compact diagram: the positive-persistence pairs as rows, the rest counted.
  size_t positive = 0;
  for (const auto& p : r.persistence.pairs) positive += p.birth > p.death;
  EXPECT_EQ(d.pairs.size(), positive);
  EXPECT_EQ(d.zero_persistence_pairs, int64_t(r.persistence.pairs.size() - positive));
  ASSERT_EQ(d.status.size(), d.pairs.size());
  for (size_t i = 0; i < d.pairs.size(); ++i) {
    EXPECT_GT(d.pairs[i].birth, d.pairs[i].death) << i;
    EXPECT_NE(d.status[i], PairStatus::kZeroPersistence) << i;
    EXPECT_TRUE(i == 0 || d.pairs[i - 1].birth_triangle < d.pairs[i].birth_triangle);
  }
  // One cage per escape event; the listed pair has status cage (or unreachable).
  std::set<int64_t> events;
  for (const Cage& cg : d.cages) {
    EXPECT_TRUE(events.insert(cg.escape_event).second)
        << "escape event " << cg.escape_event << " listed twice";
    ASSERT_GE(cg.pair, 0);
    ASSERT_LT(size_t(cg.pair), d.pairs.size());
    EXPECT_TRUE(d.status[size_t(cg.pair)] == PairStatus::kCage ||
                d.status[size_t(cg.pair)] == PairStatus::kUnreachable);
    const auto& v = r.persistence.voids;
    if (std::isinf(cg.escape_level)) {
      EXPECT_EQ(v.escape_triangle[size_t(cg.tetrahedron)], -1);
      EXPECT_EQ(cg.escape_event, -1 - int64_t(v.caged_component[size_t(cg.tetrahedron)]));
    } else {
      EXPECT_EQ(cg.escape_event, v.escape_triangle[size_t(cg.tetrahedron)]);
    }
    EXPECT_EQ(cg.escape_energy, cg.escape_level - cg.potential);
  }
  size_t listed_status =
      count_status(d, PairStatus::kCage) + count_status(d, PairStatus::kUnreachable);
  EXPECT_EQ(listed_status, d.cages.size());
}

// The escape event of each tetrahedron is what the sweep says: one triangle per component
// joining the outside, and every tetrahedron with a finite escape level has one.
TEST(Cages, EscapeEventsOfTheSweep) {
  const Complex c =
      grid_scene(10, [](int i, int j, int k) { return cup_wall(i, j, k, 2, 7, 2, 6, 2, 7); });
  const Filtration f = make_filtration(c, 90, 1.0);
  const PersistenceResult r = union_find_persistence(c, f);
  const auto& v = r.voids;
  ASSERT_EQ(v.escape_triangle.size(), c.num_tetrahedra());
  ASSERT_EQ(v.caged_component.size(), c.num_tetrahedra());
  for (size_t t = 0; t < c.num_tetrahedra(); ++t) {
    if (std::isinf(v.escape_level[t])) {
      EXPECT_EQ(v.escape_triangle[t], -1) << t;
      EXPECT_GE(v.caged_component[t], 0) << t;
    } else {
      ASSERT_GE(v.escape_triangle[t], 0) << t;
      EXPECT_EQ(v.caged_component[t], -1) << t;
      EXPECT_EQ(f.value[2][size_t(v.escape_triangle[t])], v.escape_level[t]) << t;
    }
  }
  // PHAT gives no void structure, and extract_cages refuses it.
  PersistenceResult ph;
  ph.pairs = phat_pairs(c, f);
  EXPECT_TRUE(ph.voids.escape_triangle.empty() && ph.voids.caged_component.empty());
  EXPECT_THROW(extract_cages(c, f, ph, make_checker(), CageOptions{}), std::invalid_argument);
}

TEST(Cages, TwoCupsAreTwoCagesEvenAtTheSameEnergy) {
  // Two identical cups side by side, rims at y = 7: the same escape level, but each spills
  // over its own rim (two events), so both are listed.
  const Complex c = grid_scene(14, [](int i, int j, int k) {
    return cup_wall(i, j, k, 1, 5, 2, 7, 2, 7) || cup_wall(i, j, k, 7, 11, 2, 7, 2, 7);
  });
  const SceneRun r = run(c, 90, make_checker());
  check_invariants(r);
  const DirectionCages& d = r.cages;
  ASSERT_EQ(d.cages.size(), 2u);
  EXPECT_NE(d.cages[0].escape_event, d.cages[1].escape_event);
  EXPECT_EQ(d.cages[0].escape_level, 7.0);
  EXPECT_EQ(d.cages[1].escape_level, 7.0);
  EXPECT_EQ(d.cages[0].escape_energy, d.cages[1].escape_energy);  // a tie, told apart exactly
  const bool first_left = d.cages[0].pose.x < 6;
  EXPECT_NE(first_left, d.cages[1].pose.x < 6) << "one cage per cup";
  EXPECT_EQ(count_status(d, PairStatus::kSameEscape), 0u);
}

// A cup of rim 8 split by a divider up to y = 5; the right compartment's floor is raised to
// y = 3. The right part dies when the water crosses the divider (a pair of its own), then
// the whole spills over the rim: one escape event, so one cage, the deeper (left) pose.
Complex divided_cup() {
  return grid_scene(13, [](int i, int j, int k) {
    if (cup_wall(i, j, k, 2, 10, 2, 8, 2, 7)) return true;
    if (i == 6 && j >= 2 && j <= 5 && k >= 2 && k <= 7) return true;   // divider
    if (j == 3 && i >= 6 && i <= 10 && k >= 2 && k <= 7) return true;  // raised floor
    return false;
  });
}

TEST(Cages, SubVoidsOfOneCageAreListedOnce) {
  const Complex c = divided_cup();
  const SceneRun r = run(c, 90, make_checker());
  check_invariants(r);
  const DirectionCages& d = r.cages;
  // Both compartments are voids of their own (positive persistence) ...
  std::vector<size_t> rim, divider;
  for (size_t i = 0; i < d.pairs.size(); ++i) {
    if (d.pairs[i].birth == 8.0) rim.push_back(i);
    if (d.pairs[i].birth == 5.0) divider.push_back(i);
  }
  ASSERT_EQ(rim.size(), 1u);
  ASSERT_EQ(divider.size(), 1u);
  EXPECT_EQ(d.pairs[rim[0]].death, 2.0);
  EXPECT_EQ(d.pairs[divider[0]].death, 3.0);
  // ... but one cage: the rim pair's pose in the deep compartment, and the divider pair is
  // the same cage.
  ASSERT_EQ(d.cages.size(), 1u);
  const Cage& cg = d.cages[0];
  EXPECT_EQ(cg.pair, int32_t(rim[0]));
  EXPECT_LT(cg.pose.x, 6);
  EXPECT_EQ(cg.escape_level, 8.0);
  EXPECT_EQ(d.status[rim[0]], PairStatus::kCage);
  EXPECT_EQ(d.status[divider[0]], PairStatus::kSameEscape);
  EXPECT_STREQ(pair_status_name(PairStatus::kSameEscape), "same-escape");
  // The divider pair's pose was in the right compartment, with the same escape level and
  // less energy: the listed one is the group's best.
  const auto& v = r.persistence.voids;
  size_t full = 0;  // the divider pair's index among all pairs (d.pairs is compact)
  while (r.persistence.pairs[full].birth_triangle != d.pairs[divider[0]].birth_triangle) ++full;
  const int64_t b = v.void_offsets[full], e = v.void_offsets[full + 1];
  ASSERT_LT(b, e);
  for (int64_t q = b; q < e; ++q) {
    const int32_t t = v.void_tetrahedra[size_t(q)];
    EXPECT_EQ(v.escape_triangle[size_t(t)], cg.escape_event);
    EXPECT_GE(tetrahedron_centroid_pose(c, t).y, cg.potential);
  }
}

TEST(Cages, PushingPrefersTheReachableMemberOfAGroup) {
  // The divided cup pushed along +y (the corridor comes from far ahead, +y): a block high
  // above the deep compartment makes its pose unreachable, so the shallow compartment's
  // pose, reachable and with less energy, is the group's listed cage.
  const Complex c = divided_cup();
  const SceneRun r = run(c, 90, make_checker({rect(2.2, 50, 5.8, 51)}), /*push=*/true);
  check_invariants(r);
  const DirectionCages& d = r.cages;
  ASSERT_EQ(d.cages.size(), 1u);
  EXPECT_TRUE(d.cages[0].reachable);
  EXPECT_GT(d.cages[0].pose.x, 6);
  EXPECT_EQ(d.status[size_t(d.cages[0].pair)], PairStatus::kCage);
  EXPECT_EQ(count_status(d, PairStatus::kSameEscape), 1u);
  EXPECT_EQ(count_status(d, PairStatus::kUnreachable), 0u);
  // With the deep compartment's pose reachable again, it wins.
  const SceneRun unblocked = run(c, 90, make_checker(), /*push=*/true);
  ASSERT_EQ(unblocked.cages.cages.size(), 1u);
  EXPECT_LT(unblocked.cages.cages[0].pose.x, 6);
}

TEST(Cages, CompleteCagesAreGroupedByComponent) {
  // Two closed shells; the left one has a partial divider, so its halves meet (at the
  // divider's top) but never the outside: one complete cage per shell.
  const Complex c = grid_scene(16, [](int i, int j, int k) {
    if (shell_wall(i, j, k, 1, 8, 1, 6, 1, 6) || shell_wall(i, j, k, 10, 14, 1, 5, 1, 5))
      return true;
    return i == 4 && j >= 1 && j <= 3 && k >= 1 && k <= 6;
  });
  for (const double angle : {90.0, 30.0}) {
    SCOPED_TRACE(angle);
    const SceneRun r = run(c, angle, make_checker());
    check_invariants(r);
    const DirectionCages& d = r.cages;
    ASSERT_EQ(d.cages.size(), 2u);
    for (const Cage& cg : d.cages) {
      EXPECT_EQ(cg.escape_energy, kInf);
      EXPECT_LT(cg.escape_event, 0);
    }
    EXPECT_NE(d.cages[0].pose.x < 9, d.cages[1].pose.x < 9) << "one cage per shell";
    // At 90 degrees the halves' floors tie, and both pairs may even pick the same lowest
    // tetrahedron (duplicate-pose); either way the divider pair is not listed.
    EXPECT_EQ(
        count_status(d, PairStatus::kSameEscape) + count_status(d, PairStatus::kDuplicatePose), 1u);
    if (angle == 30.0) {
      EXPECT_EQ(count_status(d, PairStatus::kSameEscape), 1u);
    }
    // The grouped pair has a finite birth (the divider), the listed ones +inf (the shells).
    for (const Cage& cg : d.cages) EXPECT_EQ(d.pairs[size_t(cg.pair)].birth, kInf);
  }
}

void expect_same(const DirectionCages& a, const DirectionCages& b) {
  EXPECT_EQ(a.angle_deg, b.angle_deg);
  EXPECT_EQ(a.force, b.force);
  EXPECT_EQ(a.zero_persistence_pairs, b.zero_persistence_pairs);
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (size_t i = 0; i < a.pairs.size(); ++i) {
    EXPECT_TRUE(a.pairs[i] == b.pairs[i]) << i;
    EXPECT_EQ(a.pairs[i].birth, b.pairs[i].birth) << i;
    EXPECT_EQ(a.pairs[i].death, b.pairs[i].death) << i;
  }
  EXPECT_TRUE(a.status == b.status);
  ASSERT_EQ(a.cages.size(), b.cages.size());
  for (size_t i = 0; i < a.cages.size(); ++i) {
    const Cage &x = a.cages[i], &y = b.cages[i];
    EXPECT_EQ(x.pair, y.pair);
    EXPECT_EQ(x.tetrahedron, y.tetrahedron);
    EXPECT_EQ(x.escape_event, y.escape_event);
    EXPECT_EQ(x.pose.x, y.pose.x);
    EXPECT_EQ(x.pose.y, y.pose.y);
    EXPECT_EQ(x.pose.theta, y.pose.theta);
    EXPECT_EQ(x.potential, y.potential);
    EXPECT_EQ(x.escape_level, y.escape_level);
    EXPECT_EQ(x.escape_energy, y.escape_energy);
    EXPECT_EQ(x.paper_energy, y.paper_energy);
    EXPECT_EQ(x.void_tetrahedra, y.void_tetrahedra);
    EXPECT_EQ(x.void_volume, y.void_volume);
    EXPECT_EQ(x.reachable, y.reachable);
  }
}

TEST(Cages, CompactDiagramRoundTrips) {
  test::TempDir dir;
  const Complex c = divided_cup();
  CagesFile cf;
  cf.filtration_content_sha256 = std::string(64, 'a');
  cf.parameters = {{"engine", "union-find"}, {"min_energy", "0.5"}, {"mode", "gravity"}};
  cf.directions.push_back(run(c, 90, make_checker()).cages);
  cf.directions.push_back(run(c, 60, make_checker()).cages);
  ASSERT_GT(cf.directions[0].zero_persistence_pairs, 100);
  write_cages(dir.file("c.h5"), cf);
  const CagesFile back = read_cages(dir.file("c.h5"));
  ASSERT_EQ(back.directions.size(), 2u);
  for (size_t k = 0; k < 2; ++k) expect_same(cf.directions[k], back.directions[k]);

  // A hand-made direction with zero-persistence rows is compacted by the writer, and its
  // cages renumbered.
  DirectionCages h;
  h.pairs = {{0, 0, 1, 1}, {1, 1, 3, 2}, {2, 2, kInf, kInf}, {3, 3, kInf, 2}};
  h.status = {PairStatus::kZeroPersistence, PairStatus::kCage, PairStatus::kZeroPersistence,
              PairStatus::kSameEscape};
  h.zero_persistence_pairs = 5;
  Cage cg;
  cg.pair = 1;
  cg.tetrahedron = 1;
  cg.escape_event = 7;
  h.cages = {cg};
  CagesFile hf = cf;
  hf.directions = {h};
  write_cages(dir.file("h.h5"), hf);
  const DirectionCages hb = read_cages(dir.file("h.h5")).directions.at(0);
  ASSERT_EQ(hb.pairs.size(), 2u);
  EXPECT_EQ(hb.pairs[0].birth_triangle, 1);
  EXPECT_EQ(hb.pairs[1].birth_triangle, 3);
  EXPECT_EQ(hb.zero_persistence_pairs, 7);
  EXPECT_EQ(hb.status, (std::vector<PairStatus>{PairStatus::kCage, PairStatus::kSameEscape}));
  ASSERT_EQ(hb.cages.size(), 1u);
  EXPECT_EQ(hb.cages[0].pair, 0);
  EXPECT_EQ(hb.cages[0].escape_event, 7);
  // Compacting twice changes nothing.
  DirectionCages twice = hb;
  drop_zero_persistence_pairs(twice);
  expect_same(twice, hb);
}

}  // namespace
}  // namespace ebcs
