// The H2 engines: union-find against PHAT's twist reduction, the union-find VoidStructure
// against brute-force searches, and constructed complexes with known cages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"
#include "common/util/errors.h"
#include "support/synthetic_complex.h"

namespace ebcs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// "union-find": pairs and voids; "phat": the reference pairs (no voids).
PersistenceResult run(const char* engine, const Complex& c, const Filtration& f) {
  if (std::string(engine) == "phat") {
    PersistenceResult r;
    r.pairs = phat_pairs(c, f);
    return r;
  }
  return union_find_persistence(c, f);
}

// Pairs equal in every field.
void expect_same_pairs(const std::vector<PersistencePair>& a, const std::vector<PersistencePair>& b,
                       const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].birth_triangle, b[i].birth_triangle) << what << " pair " << i;
    ASSERT_EQ(a[i].death_tetrahedron, b[i].death_tetrahedron) << what << " pair " << i;
    ASSERT_EQ(a[i].birth, b[i].birth) << what << " pair " << i;
    ASSERT_EQ(a[i].death, b[i].death) << what << " pair " << i;
  }
}

// Each void is exactly the component of its death tetrahedron among the 3-cells and triangles
// that come after the birth triangle in the order (i.e. before it in the increasing sweep).
void check_voids_brute_force(const Complex& c, const Filtration& f, const PersistenceResult& r) {
  const FiltrationPositions pos = filtration_positions(f);
  const VoidStructure& v = r.voids;
  ASSERT_EQ(v.void_offsets.size(), r.pairs.size() + 1);
  ASSERT_EQ(v.void_offsets.front(), 0);
  ASSERT_EQ(v.void_offsets.back(), int64_t(v.void_tetrahedra.size()));
  std::vector<int32_t> mark(c.num_tetrahedra(), -1);
  for (size_t i = 0; i < r.pairs.size(); ++i) {
    const PersistencePair& p = r.pairs[i];
    ASSERT_TRUE(i == 0 || r.pairs[i - 1].birth_triangle < p.birth_triangle);
    ASSERT_EQ(p.birth, f.value[2][size_t(p.birth_triangle)]);
    ASSERT_EQ(p.death, f.value[3][size_t(p.death_tetrahedron)]);
    ASSERT_GE(p.birth, p.death);
    const int64_t pt = pos[2][size_t(p.birth_triangle)];
    // BFS from the death tetrahedron.
    std::vector<int32_t> component{p.death_tetrahedron}, stack{p.death_tetrahedron};
    mark[size_t(p.death_tetrahedron)] = int32_t(i);
    ASSERT_GT(pos[3][size_t(p.death_tetrahedron)], pt);
    while (!stack.empty()) {
      const int32_t t = stack.back();
      stack.pop_back();
      for (const int32_t tr : c.tetrahedron_triangles[size_t(t)]) {
        if (pos[2][size_t(tr)] <= pt) continue;
        ASSERT_LE(f.value[2][size_t(tr)], p.birth);
        for (const int32_t u : c.triangle_cofaces[size_t(tr)]) {
          ASSERT_NE(u, kOutside) << "void " << i << " reaches the outside";
          if (pos[3][size_t(u)] <= pt || mark[size_t(u)] == int32_t(i)) continue;
          mark[size_t(u)] = int32_t(i);
          component.push_back(u);
          stack.push_back(u);
        }
      }
    }
    std::vector<int32_t> listed(v.void_tetrahedra.begin() + v.void_offsets[i],
                                v.void_tetrahedra.begin() + v.void_offsets[i + 1]);
    std::sort(listed.begin(), listed.end());
    std::sort(component.begin(), component.end());
    ASSERT_EQ(listed, component) << "void " << i;
    // The death tetrahedron is the void's last to enter the decreasing filtration.
    for (const int32_t t : component)
      ASSERT_LE(pos[3][size_t(t)], pos[3][size_t(p.death_tetrahedron)]);
    // The birth triangle separates the void from another component.
    const auto& cf = c.triangle_cofaces[size_t(p.birth_triangle)];
    const bool in0 = cf[0] != kOutside && mark[size_t(cf[0])] == int32_t(i);
    const bool in1 = cf[1] != kOutside && mark[size_t(cf[1])] == int32_t(i);
    ASSERT_NE(in0, in1) << "void " << i;
  }
}

// escape_level against a BFS from the outside over the cells and triangles with value <= c.
void check_escape_brute_force(const Complex& c, const Filtration& f, const PersistenceResult& r) {
  const std::vector<double>& esc = r.voids.escape_level;
  ASSERT_EQ(esc.size(), c.num_tetrahedra());
  for (size_t t = 0; t < esc.size(); ++t) ASSERT_GE(esc[t], f.value[3][t]);
  std::vector<double> levels;
  for (const double x : f.value[2])
    if (x != kInf) levels.push_back(x);
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  if (levels.empty()) return;
  // Every tetrahedron's adjacent triangles, for the BFS.
  std::vector<int32_t> hull;
  for (size_t tr = 0; tr < c.num_triangles(); ++tr)
    if (c.triangle_cofaces[tr][0] == kOutside) hull.push_back(int32_t(tr));
  for (int q = 0; q <= 8; ++q) {
    const double level = levels[size_t(q * int64_t(levels.size() - 1) / 8)];
    std::vector<uint8_t> reached(c.num_tetrahedra(), 0);
    std::vector<int32_t> stack;
    for (const int32_t tr : hull)
      if (f.value[2][size_t(tr)] <= level) {
        const int32_t t = c.triangle_cofaces[size_t(tr)][1];
        if (!reached[size_t(t)]) reached[size_t(t)] = 1, stack.push_back(t);
      }
    while (!stack.empty()) {
      const int32_t t = stack.back();
      stack.pop_back();
      for (const int32_t tr : c.tetrahedron_triangles[size_t(t)]) {
        if (f.value[2][size_t(tr)] > level) continue;
        for (const int32_t u : c.triangle_cofaces[size_t(tr)])
          if (u != kOutside && !reached[size_t(u)]) reached[size_t(u)] = 1, stack.push_back(u);
      }
    }
    for (size_t t = 0; t < c.num_tetrahedra(); ++t)
      ASSERT_EQ(bool(reached[t]), esc[t] <= level) << "tetrahedron " << t << " level " << level;
  }
}

struct Case {
  Complex complex;
  std::string name;
};

std::vector<Case> random_cases() {
  std::vector<Case> cases;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const size_t n = 150 + 60 * seed;
    Complex c = test::complex_from_points(test::random_points(n, seed));
    const int kind = int(seed % 3);
    if (kind == 1) {
      std::vector<uint8_t> marked(c.num_vertices());
      std::mt19937_64 rng(seed * 7);
      for (auto& m : marked) m = (rng() % 100) < 35;
      test::set_alpha_full_subcomplex(c, marked);
    } else if (kind == 2) {
      test::set_alpha_random_closure(c, seed * 13, {0.02, 0.05, 0.08, 0.04});
    }
    const bool quantize = seed % 2 == 0;
    if (quantize) test::quantize_xy(c, 3 + int(seed % 4));
    cases.push_back({std::move(c), "seed " + std::to_string(seed) + " alpha kind " +
                                       std::to_string(kind) + (quantize ? " quantized" : "")});
  }
  return cases;
}

TEST(PersistenceEngineOption, NamesAndUnknown) {
  EXPECT_EQ(parse_persistence_engine("union-find"), PersistenceCheck::kNone);
  EXPECT_EQ(parse_persistence_engine("phat"), PersistenceCheck::kPhat);
  EXPECT_EQ(parse_persistence_engine(kDefaultPersistenceEngine), PersistenceCheck::kNone);
  try {
    parse_persistence_engine("gudhi");
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("gudhi"), std::string::npos);
    EXPECT_NE(msg.find("union-find"), std::string::npos);
    EXPECT_NE(msg.find("phat"), std::string::npos);
  }
}

TEST(PersistenceEngines, UnionFindMatchesPhatOnRandomComplexes) {
  size_t total_pairs = 0, persistent = 0, infinite_birth = 0;
  std::mt19937_64 rng(2024);
  for (const Case& cs : random_cases()) {
    for (int dir = 0; dir < 3; ++dir) {
      const double angle = dir == 0 ? 90.0 : double(rng() % 36000) / 100.0;
      const Filtration f = make_filtration(cs.complex, angle, 1.5);
      const PersistenceResult uf = run("union-find", cs.complex, f);
      const PersistenceResult ph = run("phat", cs.complex, f);
      expect_same_pairs(uf.pairs, ph.pairs, cs.name + " angle " + std::to_string(angle));
      EXPECT_TRUE(ph.voids.void_offsets.empty() && ph.voids.escape_level.empty());
      total_pairs += uf.pairs.size();
      for (const auto& p : uf.pairs) {
        persistent += p.birth > p.death;
        infinite_birth += p.birth == kInf && p.death != kInf;
      }
    }
  }
  // The comparison is not vacuous: many pairs, real voids, and cages closed by A.
  EXPECT_GT(total_pairs, 1000u);
  EXPECT_GT(persistent, 40u);
  EXPECT_GT(infinite_birth, 0u);
}

TEST(PersistenceEngines, VoidStructureMatchesBruteForce) {
  size_t cages = 0;
  for (const Case& cs : random_cases()) {
    for (const double angle : {17.0, 90.0}) {
      const Filtration f = make_filtration(cs.complex, angle, 1.0);
      const PersistenceResult r = run("union-find", cs.complex, f);
      SCOPED_TRACE(cs.name + " angle " + std::to_string(angle));
      check_voids_brute_force(cs.complex, f, r);
      check_escape_brute_force(cs.complex, f, r);
      for (size_t t = 0; t < cs.complex.num_tetrahedra(); ++t)
        cages += r.voids.escape_level[t] == kInf && f.value[3][t] != kInf;
    }
  }
  EXPECT_GT(cages, 0u);
}

// `got` holds exactly the pairs of `from` that `keep` accepts, in order, with the same voids,
// and the same escape structure; `count`: how many.
template <class Keep>
void expect_kept_pairs(const PersistenceResult& from, const PersistenceResult& got, Keep keep,
                       const std::string& what, size_t& count) {
  auto void_of = [](const PersistenceResult& r, size_t i) {
    return std::vector<int32_t>(r.voids.void_tetrahedra.begin() + r.voids.void_offsets[i],
                                r.voids.void_tetrahedra.begin() + r.voids.void_offsets[i + 1]);
  };
  std::vector<PersistencePair> expected;
  std::vector<std::vector<int32_t>> voids;
  for (size_t i = 0; i < from.pairs.size(); ++i) {
    if (!keep(from.pairs[i])) continue;
    expected.push_back(from.pairs[i]);
    voids.push_back(void_of(from, i));
  }
  count = expected.size();
  expect_same_pairs(got.pairs, expected, what);
  ASSERT_EQ(got.voids.void_offsets.size(), expected.size() + 1);
  for (size_t i = 0; i < expected.size(); ++i)
    ASSERT_EQ(void_of(got, i), voids[i]) << what << ": void " << i;
  EXPECT_EQ(got.voids.escape_level, from.voids.escape_level);
  EXPECT_EQ(got.voids.escape_triangle, from.voids.escape_triangle);
  EXPECT_EQ(got.voids.caged_component, from.voids.caged_component);
}

// Keeping the positive pairs only: exactly the kAll pairs of positive persistence, in order,
// with the same voids, and the same escape structure; the others counted.
TEST(PersistenceEngines, PositivePairsAreTheVoidsOfAllPairs) {
  size_t kept = 0, dropped = 0;
  for (const Case& cs : random_cases()) {
    for (const double angle : {17.0, 90.0, 241.5}) {
      const Filtration f = make_filtration(cs.complex, angle, 1.0);
      const PersistenceResult all = union_find_persistence(cs.complex, f);
      const PersistenceResult pos =
          union_find_persistence(cs.complex, f, PersistencePairs::kPositive);
      SCOPED_TRACE(cs.name + " angle " + std::to_string(angle));
      EXPECT_EQ(all.zero_persistence_pairs, 0);
      size_t positive = 0;
      expect_kept_pairs(
          all, pos, [](const PersistencePair& p) { return p.birth > p.death; }, "positive pairs",
          positive);
      EXPECT_EQ(pos.zero_persistence_pairs, int64_t(all.pairs.size() - positive));
      kept += positive;
      dropped += size_t(pos.zero_persistence_pairs);
    }
  }
  EXPECT_GT(kept, 40u);
  EXPECT_GT(dropped, 1000u);
}

// Stopping before the +inf simplices: exactly the positive pairs born at a finite level, in
// order, with the same voids and the same escape structure (what best_cages reads). Fails if
// the sweep stops later (pairs born at +inf kept) or earlier (finite ones lost).
TEST(PersistenceEngines, FiniteBirthPairsAreThePositiveOnesBornFinite) {
  size_t kept = 0, left_out = 0;
  for (const Case& cs : random_cases()) {
    for (const double angle : {17.0, 90.0, 241.5}) {
      const Filtration f = make_filtration(cs.complex, angle, 1.0);
      const PersistenceResult pos =
          union_find_persistence(cs.complex, f, PersistencePairs::kPositive);
      const PersistenceResult fin =
          union_find_persistence(cs.complex, f, PersistencePairs::kFiniteBirth);
      SCOPED_TRACE(cs.name + " angle " + std::to_string(angle));
      size_t finite = 0;
      expect_kept_pairs(
          pos, fin, [](const PersistencePair& p) { return p.birth != kInf; }, "finite-birth pairs",
          finite);
      kept += finite;
      left_out += pos.pairs.size() - finite;
    }
  }
  EXPECT_GT(kept, 40u);
  EXPECT_GT(left_out, 0u);
}

// Grid helpers: vertex (i, j, k) of grid_points(n).
struct GridIndex {
  int n;
  std::array<int, 3> ijk(int32_t v) const { return {v / (n * n), (v / n) % n, v % n}; }
};

// Preconditions of the constructed cases: every tetrahedron lies in one grid cube.
void expect_tetrahedra_in_cubes(const Complex& c, const GridIndex& g) {
  for (const auto& t : c.tetrahedra)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int k = 0; k < 3; ++k)
          ASSERT_LE(std::abs(g.ijk(t[size_t(a)])[size_t(k)] - g.ijk(t[size_t(b)])[size_t(k)]), 1);
}

TEST(PersistenceEngines, SphereShellIsACompleteCage) {
  // A = the full subcomplex on a closed cubical shell of the grid: the region inside can
  // never leave, whatever the direction.
  const int n = 9;
  const GridIndex g{n};
  Complex c = test::complex_from_points(test::grid_points(n, 1.0));
  expect_tetrahedra_in_cubes(c, g);
  auto dist = [&](int32_t v) {
    const auto p = g.ijk(v);
    return std::max({std::abs(p[0] - 4), std::abs(p[1] - 4), std::abs(p[2] - 4)});
  };
  std::vector<uint8_t> shell(c.num_vertices());
  for (size_t v = 0; v < shell.size(); ++v) shell[v] = dist(int32_t(v)) == 2;
  test::set_alpha_full_subcomplex(c, shell);
  std::vector<int32_t> inner;
  for (size_t t = 0; t < c.num_tetrahedra(); ++t) {
    bool inside = true;
    for (const int32_t v : c.tetrahedra[t]) inside = inside && dist(v) <= 2;
    if (inside && !c.tetrahedron_in_alpha[t]) inner.push_back(int32_t(t));
  }
  ASSERT_GT(inner.size(), 100u);
  for (const double angle : {0.0, 30.0, 90.0, 211.0}) {
    const Filtration f = make_filtration(c, angle, 1.0);
    const PersistenceResult r = run("union-find", c, f);
    expect_same_pairs(r.pairs, run("phat", c, f).pairs, "shell angle " + std::to_string(angle));
    std::vector<size_t> cages;
    for (size_t i = 0; i < r.pairs.size(); ++i)
      if (r.pairs[i].birth == kInf && r.pairs[i].death != kInf) cages.push_back(i);
    ASSERT_EQ(cages.size(), 1u) << angle;
    const size_t k = cages[0];
    std::vector<int32_t> listed(r.voids.void_tetrahedra.begin() + r.voids.void_offsets[k],
                                r.voids.void_tetrahedra.begin() + r.voids.void_offsets[k + 1]);
    std::sort(listed.begin(), listed.end());
    EXPECT_EQ(listed, inner);
    double lowest = kInf;
    for (const int32_t t : inner) lowest = std::min(lowest, f.value[3][size_t(t)]);
    EXPECT_EQ(r.pairs[k].death, lowest);
    EXPECT_TRUE(c.triangle_in_alpha[size_t(r.pairs[k].birth_triangle)]);
    std::vector<uint8_t> is_inner(c.num_tetrahedra(), 0);
    for (const int32_t t : inner) is_inner[size_t(t)] = 1;
    for (size_t t = 0; t < c.num_tetrahedra(); ++t) {
      const bool caged = is_inner[t] || c.tetrahedron_in_alpha[t];
      ASSERT_EQ(r.voids.escape_level[t] == kInf, caged) << t;
    }
    check_voids_brute_force(c, f, r);
  }
}

TEST(PersistenceEngines, CupUnderGravityHoldsUntilTheRim) {
  // A cup: floor at y = 2, walls up to the rim at y = 6, open at the top, closed in z, inside
  // a 10^3 grid. Gravity down (alpha = 90, F = 2): P = 2 y, so the cup holds its inside until
  // level 2 * 6 = 12; the void is born at 12 and dies at the floor level 4.
  const int n = 10;
  const GridIndex g{n};
  Complex c = test::complex_from_points(test::grid_points(n, 1.0));
  expect_tetrahedra_in_cubes(c, g);
  auto in_box = [](const std::array<int, 3>& p) {
    return p[0] >= 2 && p[0] <= 7 && p[2] >= 2 && p[2] <= 7 && p[1] >= 2 && p[1] <= 6;
  };
  std::vector<uint8_t> wall(c.num_vertices());
  for (size_t v = 0; v < wall.size(); ++v) {
    const auto p = g.ijk(int32_t(v));
    wall[v] = in_box(p) && (p[0] == 2 || p[0] == 7 || p[2] == 2 || p[2] == 7 || p[1] == 2);
  }
  test::set_alpha_full_subcomplex(c, wall);
  std::vector<uint8_t> inside(c.num_tetrahedra(), 0);
  size_t num_inside = 0;
  for (size_t t = 0; t < c.num_tetrahedra(); ++t) {
    bool all = !c.tetrahedron_in_alpha[t];
    for (const int32_t v : c.tetrahedra[t]) all = all && in_box(g.ijk(v));
    inside[t] = all;
    num_inside += all;
  }
  ASSERT_GT(num_inside, 100u);

  const Filtration f = make_filtration(c, 90, 2.0);
  const PersistenceResult r = run("union-find", c, f);
  expect_same_pairs(r.pairs, run("phat", c, f).pairs, "cup");
  check_voids_brute_force(c, f, r);
  check_escape_brute_force(c, f, r);
  std::vector<size_t> rim;
  for (size_t i = 0; i < r.pairs.size(); ++i)
    if (r.pairs[i].birth == 12.0 && r.pairs[i].death < 12.0) rim.push_back(i);
  ASSERT_EQ(rim.size(), 1u);
  const size_t k = rim[0];
  EXPECT_EQ(r.pairs[k].death, 4.0);
  std::vector<uint8_t> listed(c.num_tetrahedra(), 0);
  for (int64_t q = r.voids.void_offsets[k]; q < r.voids.void_offsets[k + 1]; ++q)
    listed[size_t(r.voids.void_tetrahedra[size_t(q)])] = 1;
  for (size_t t = 0; t < c.num_tetrahedra(); ++t) {
    if (inside[t]) {
      ASSERT_TRUE(listed[t]) << t;
      ASSERT_EQ(r.voids.escape_level[t], 12.0) << t;
    } else {
      // Beyond the inside, only cells entering at the rim level itself can be in the void,
      // and everything escapes at its own level.
      if (listed[t]) {
        ASSERT_EQ(f.value[3][t], 12.0) << t;
      }
      ASSERT_EQ(r.voids.escape_level[t], f.value[3][t]) << t;
    }
  }
  // Every other pair has no persistence: the cup is the only void.
  for (size_t i = 0; i < r.pairs.size(); ++i)
    if (i != k) {
      ASSERT_EQ(r.pairs[i].birth, r.pairs[i].death) << i;
    }

  // Turned over (uphill is -y, the cup opens downhill), nothing is caged.
  const Filtration up = make_filtration(c, 270, 2.0);
  const PersistenceResult ru = run("union-find", c, up);
  expect_same_pairs(ru.pairs, run("phat", c, up).pairs, "cup turned over");
  for (size_t t = 0; t < c.num_tetrahedra(); ++t)
    ASSERT_EQ(ru.voids.escape_level[t], up.value[3][t]) << t;
  for (const auto& p : ru.pairs) ASSERT_EQ(p.birth, p.death);
}

TEST(PersistenceEngines, RejectAnOrderWithCofacesFirst) {
  const Complex c = test::complex_from_points(test::random_points(120, 9));
  Filtration f = make_filtration(c, 45, 1);
  const FiltrationPositions pos = filtration_positions(f);
  // Move tetrahedron 0 before its first triangle.
  const int64_t pt = pos[3][0];
  const int64_t pf = pos[2][size_t(c.tetrahedron_triangles[0][0])];
  std::swap(f.order[size_t(pt)], f.order[size_t(pf)]);
  EXPECT_THROW(run("union-find", c, f), std::invalid_argument);
  EXPECT_THROW(run("phat", c, f), std::invalid_argument);
  Filtration wrong = make_filtration(c, 45, 1);
  wrong.value[3].pop_back();
  EXPECT_THROW(run("union-find", c, wrong), std::invalid_argument);
  EXPECT_THROW(run("phat", c, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace ebcs
