// make_filtration: values, the simplexwise order (decreasing value, faces first on ties, then
// index), thread independence, and input checks.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "common/complex/periodic_complex.h"
#include "common/persistence/filtration.h"
#include "support/filtration_reference.h"
#include "support/synthetic_complex.h"

namespace ebcs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Complex random_complex(size_t n, uint64_t seed, bool quantize) {
  Complex c = test::complex_from_points(test::random_points(n, seed));
  test::set_alpha_random_closure(c, seed + 1, {0.02, 0.02, 0.03, 0.05});
  if (quantize) test::quantize_xy(c, 4);
  return c;
}

template <size_t K>
void expect_values(const std::vector<std::array<int32_t, K>>& simplices,
                   const std::vector<uint8_t>& in_alpha, const std::vector<double>& value,
                   const Complex& c, double gx, double gy) {
  ASSERT_EQ(value.size(), simplices.size());
  for (size_t i = 0; i < simplices.size(); ++i) {
    double expected = kInf;
    if (!in_alpha[i])
      for (const int32_t v : simplices[i])
        expected = std::min(
            expected, gx * c.vertex_position[size_t(v)][0] + gy * c.vertex_position[size_t(v)][1]);
    ASSERT_EQ(value[i], expected) << "simplex " << i;
  }
}

TEST(PotentialGradient, AxisDirectionsAreExact) {
  EXPECT_EQ(potential_gradient(0, 2), (std::array<double, 2>{2, 0}));
  EXPECT_EQ(potential_gradient(90, 2), (std::array<double, 2>{0, 2}));
  EXPECT_EQ(potential_gradient(180, 1), (std::array<double, 2>{-1, 0}));
  EXPECT_EQ(potential_gradient(270, 1), (std::array<double, 2>{0, -1}));
  EXPECT_EQ(potential_gradient(-90, 1), (std::array<double, 2>{0, -1}));
  EXPECT_EQ(potential_gradient(450, 3), (std::array<double, 2>{0, 3}));
  const auto g = potential_gradient(30, 2);
  EXPECT_NEAR(g[0], std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(g[1], 1.0, 1e-15);
  EXPECT_THROW(potential_gradient(std::nan(""), 1), std::invalid_argument);
  EXPECT_THROW(potential_gradient(10, kInf), std::invalid_argument);
}

TEST(Filtration, ValuesFollowTheDefinition) {
  const Complex c = random_complex(300, 11, false);
  ASSERT_TRUE(test::alpha_is_closed(c));
  const Filtration f = make_filtration(c, 37.5, 1.7);
  EXPECT_EQ(f.angle_deg, 37.5);
  EXPECT_EQ(f.force, 1.7);
  const auto g = potential_gradient(37.5, 1.7);
  std::vector<std::array<int32_t, 1>> vertices(c.num_vertices());
  for (size_t v = 0; v < vertices.size(); ++v) vertices[v] = {int32_t(v)};
  expect_values(vertices, c.vertex_in_alpha, f.value[0], c, g[0], g[1]);
  expect_values(c.edges, c.edge_in_alpha, f.value[1], c, g[0], g[1]);
  expect_values(c.triangles, c.triangle_in_alpha, f.value[2], c, g[0], g[1]);
  expect_values(c.tetrahedra, c.tetrahedron_in_alpha, f.value[3], c, g[0], g[1]);
  size_t in_alpha = 0;
  for (const double v : f.value[3]) in_alpha += v == kInf;
  EXPECT_GT(in_alpha, 0u);  // the case exercises +inf
}

TEST(Filtration, OrderMatchesReferenceSort) {
  int cases = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    for (const bool quantize : {false, true}) {
      const Complex c = random_complex(200 + 50 * seed, seed, quantize);
      for (const double angle : {0.0, 90.0, 123.4, 250.0}) {
        const Filtration f = make_filtration(c, angle, 1.0);
        ASSERT_EQ(f.order, test::reference_order(f)) << "seed " << seed << " angle " << angle;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 48);
}

TEST(Filtration, FacesBeforeCofacesAndDecreasingValues) {
  for (const bool quantize : {false, true}) {
    const Complex c = random_complex(600, 5, quantize);
    const Filtration f = make_filtration(c, 90, 1.0);
    const FiltrationPositions pos = filtration_positions(f);
    size_t total = 0;
    for (int d = 0; d < 4; ++d) total += f.value[d].size();
    ASSERT_EQ(f.order.size(), total);
    size_t ties = 0;
    for (size_t p = 1; p < f.order.size(); ++p) {
      const int64_t a = f.order[p - 1], b = f.order[p];
      const double va = f.value[SimplexId::dim(a)][size_t(SimplexId::index(a))];
      const double vb = f.value[SimplexId::dim(b)][size_t(SimplexId::index(b))];
      ASSERT_GE(va, vb) << p;
      ties += va == vb;
    }
    EXPECT_GT(ties, total / 2);  // ties are the common case
    for (size_t e = 0; e < c.num_edges(); ++e)
      for (const int32_t v : c.edges[e]) ASSERT_LT(pos[0][size_t(v)], pos[1][e]);
    for (size_t t = 0; t < c.num_triangles(); ++t)
      for (const int32_t e : c.triangle_edges[t]) ASSERT_LT(pos[1][size_t(e)], pos[2][t]);
    for (size_t t = 0; t < c.num_tetrahedra(); ++t)
      for (const int32_t tr : c.tetrahedron_triangles[t]) ASSERT_LT(pos[2][size_t(tr)], pos[3][t]);
    // Positions invert the order.
    for (size_t p = 0; p < f.order.size(); ++p)
      ASSERT_EQ(pos[size_t(SimplexId::dim(f.order[p]))][size_t(SimplexId::index(f.order[p]))],
                int64_t(p));
  }
}

TEST(Filtration, IdenticalForAnyThreadCountAndRepeatable) {
  const Complex c = random_complex(4000, 77, true);
  Filtration one, two, any, again;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    one = make_filtration(c, 200.0, 0.5);
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    two = make_filtration(c, 200.0, 0.5);
  }
  any = make_filtration(c, 200.0, 0.5);
  again = make_filtration(c, 200.0, 0.5);
  for (const Filtration* f : {&two, &any, &again}) {
    EXPECT_EQ(f->order, one.order);
    for (int d = 0; d < 4; ++d) EXPECT_EQ(f->value[d], one.value[d]);
  }
  EXPECT_EQ(one.order, test::reference_order(one));
}

TEST(Filtration, ExactTiesAlongAnAxis) {
  // On a grid with gravity along y, every vertex of a row has exactly the same potential.
  Complex c = test::complex_from_points(test::grid_points(5, 0.5));
  const Filtration f = make_filtration(c, 90, 3.0);
  for (size_t v = 0; v < c.num_vertices(); ++v)
    ASSERT_EQ(f.value[0][v], 3.0 * c.vertex_position[v][1]);
  EXPECT_EQ(f.order, test::reference_order(f));
  // The first simplex is the lowest-index vertex of the top row (y = 2): vertex (0, 4, 0).
  EXPECT_EQ(f.order.front(), SimplexId::make(0, 4 * 5));
}

TEST(Filtration, RejectsBadInput) {
  Complex c = random_complex(100, 3, false);
  EXPECT_THROW(make_filtration(c, std::nan(""), 1), std::invalid_argument);
  EXPECT_THROW(make_filtration(c, 0, std::nan("")), std::invalid_argument);
  Complex bad = c;
  bad.triangle_in_alpha.pop_back();
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);
  bad = c;
  bad.vertex_position[3][0] = kInf;
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);
  bad = c;
  bad.edges[0][1] = int32_t(c.num_vertices());
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);

  Filtration f = make_filtration(c, 10, 1);
  Filtration broken = f;
  broken.order[5] = broken.order[6];  // a duplicate, so one simplex is missing
  EXPECT_THROW(filtration_positions(broken), std::invalid_argument);
  broken = f;
  broken.order.pop_back();
  EXPECT_THROW(filtration_positions(broken), std::invalid_argument);
}

}  // namespace
}  // namespace ebcs

namespace ebcs {
namespace {

// reorder_changed (in place: the others to the front, the changed merged in from the back)
// gives the order a full sort gives, for few changes (the merge) and many (the re-sort), with
// ties, +inf and changes to the first and last places.
// The walk around an edge finds the triangles the whole table lists, on interior edges (a
// cycle of cofaces) and on the hull (a path between two ends at the outside cell), in a
// Delaunay complex and in a periodic one.
TEST(TrianglesAroundEdge, EqualTheTable) {
  std::vector<Complex> complexes;
  for (uint64_t seed = 1; seed <= 3; ++seed) complexes.push_back(random_complex(300, seed, false));
  {
    std::mt19937_64 g(4);
    std::uniform_real_distribution<double> u(-2, 2), t(0, 2 * 3.14159265358979323846 * 0.5);
    std::vector<double> x, y, theta, r;
    for (int i = 0; i < 1500; ++i) {
      x.push_back(u(g)), y.push_back(u(g)), theta.push_back(t(g) / 0.5), r.push_back(1e-4);
    }
    complexes.push_back(
        build_periodic_complex(x, y, theta, r, 0.5, BBox{-2.5, -2.5, 2.5, 2.5}, {}));
  }
  int64_t hull = 0, interior = 0;
  for (const Complex& c : complexes) {
    const EdgeTriangles table = edge_triangles(c);
    // Some of the edges, in another order (what kCovered gathers): the same rows.
    std::vector<int32_t> some;
    for (size_t e = c.num_edges(); e-- > 0;)
      if (e % 3 == 0) some.push_back(int32_t(e));
    const EdgeTriangles rows = edge_triangles(c, some);
    ASSERT_EQ(rows.start.size(), some.size() + 1);
    // Passing over only the triangles on those edges (as make_filtration passes over the open
    // ones) gives the same rows; a triangle out of range is refused.
    std::vector<int32_t> among(rows.triangle.begin(), rows.triangle.end());
    std::sort(among.begin(), among.end());
    among.erase(std::unique(among.begin(), among.end()), among.end());
    ASSERT_LT(among.size(), c.num_triangles());
    const EdgeTriangles fewer = edge_triangles(c, some, &among);
    EXPECT_EQ(fewer.start, rows.start);
    EXPECT_EQ(fewer.triangle, rows.triangle);
    among.push_back(int32_t(c.num_triangles()));
    EXPECT_THROW(edge_triangles(c, some, &among), std::invalid_argument);
    for (size_t k = 0; k < some.size(); ++k) {
      const size_t e = size_t(some[k]);
      ASSERT_EQ(std::vector<int32_t>(rows.triangle.begin() + rows.start[k],
                                     rows.triangle.begin() + rows.start[k + 1]),
                std::vector<int32_t>(table.triangle.begin() + table.start[e],
                                     table.triangle.begin() + table.start[e + 1]))
          << "edge " << e;
    }
    for (size_t e = 0; e < c.num_edges(); ++e) {
      const std::vector<int32_t> listed(table.triangle.begin() + table.start[e],
                                        table.triangle.begin() + table.start[e + 1]);
      ASSERT_FALSE(listed.empty());
      for (const int32_t t0 : {listed.front(), listed.back()})
        ASSERT_EQ(triangles_around_edge(c, int32_t(e), t0), listed) << "edge " << e;
      bool outside = false;
      for (const int32_t t : listed)
        outside = outside || c.triangle_cofaces[size_t(t)][0] == kOutside;
      ++(outside ? hull : interior);
    }
    // A triangle not on the edge is refused.
    for (int32_t t = 0; size_t(t) < c.num_triangles(); ++t) {
      const auto& te = c.triangle_edges[size_t(t)];
      if (te[0] != 0 && te[1] != 0 && te[2] != 0) {
        EXPECT_THROW(triangles_around_edge(c, 0, t), std::invalid_argument);
        break;
      }
    }
  }
  EXPECT_GT(hull, 0);
  EXPECT_GT(interior, 1000);
}

TEST(ReorderChanged, EqualsAFullSort) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    Filtration f;
    const size_t sizes[4] = {50, 300, 500, 200};
    std::uniform_int_distribution<int> level(0, trial % 2 ? 20 : 100000);  // ties when coarse
    for (int d = 0; d < 4; ++d) {
      f.value[d].resize(sizes[d]);
      for (double& v : f.value[d]) v = level(rng) % 17 == 0 ? std::numeric_limits<double>::infinity() : level(rng);
    }
    sort_filtration(f);
    const size_t total = f.order.size();
    const size_t changes = trial < 30 ? 1 + size_t(trial) % 12 : total / 8;  // merge / re-sort
    const Filtration made = f;
    std::vector<ChangedValue> changed;
    for (size_t c = 0; c < changes; ++c) {
      const int64_t id = c == 0 ? f.order.front() : c == 1 ? f.order.back()
                                                          : f.order[rng() % total];
      const double was = made.value[SimplexId::dim(id)][size_t(SimplexId::index(id))];
      f.value[SimplexId::dim(id)][size_t(SimplexId::index(id))] =
          rng() % 5 == 0 ? std::numeric_limits<double>::infinity() : double(level(rng));
      changed.push_back({id, was});
      if (c % 3 == 0) changed.push_back({id, was});  // named twice
    }
    Filtration full = f;
    sort_filtration(full);
    reorder_changed(f, changed);
    ASSERT_EQ(f.order, full.order) << "trial " << trial;
  }
}

// Changed simplices side by side in the order (its first places, a run in the middle, its
// last places), values kept, and to and from +inf: block moves that meet. A change named with
// a value it did not have when the order was made is refused.
TEST(ReorderChanged, RunsOfNeighboursAndTheEarlierValue) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    Filtration f;
    const size_t sizes[4] = {200, 900, 1400, 600};
    std::uniform_int_distribution<int> level(0, trial % 3 == 0 ? 30 : 1000000);
    for (int d = 0; d < 4; ++d) {
      f.value[d].resize(sizes[d]);
      for (double& v : f.value[d])
        v = level(rng) % 7 == 0 ? std::numeric_limits<double>::infinity() : level(rng);
    }
    sort_filtration(f);
    const Filtration made = f;
    const size_t total = f.order.size();
    const size_t run = 1 + size_t(trial) % 16;  // 3 runs, at most total / 64: moved, not sorted
    const size_t starts[3] = {0, size_t(rng() % (total - run)), total - run};
    std::vector<ChangedValue> changed;
    for (const size_t at : starts)
      for (size_t p = at; p < at + run; ++p) {
        const int64_t id = f.order[p];
        double& v = f.value[SimplexId::dim(id)][size_t(SimplexId::index(id))];
        changed.push_back({id, v});
        const int how = int(rng() % 4);
        if (how == 1) v = std::numeric_limits<double>::infinity();
        if (how == 2) v = double(level(rng));
        if (how == 3 && v != std::numeric_limits<double>::infinity()) v += 0.5;
      }
    Filtration full = f;
    sort_filtration(full);
    Filtration moved = f;
    reorder_changed(moved, changed);
    ASSERT_EQ(moved.order, full.order) << "trial " << trial;
    // The same simplices named with values they did not have: not found where they would be
    // (a whole sort, for many changes, reads no earlier value).
    std::vector<ChangedValue> wrong = changed;
    wrong[0].was = made.value[SimplexId::dim(wrong[0].id)][size_t(SimplexId::index(wrong[0].id))] ==
                           std::numeric_limits<double>::infinity()
                       ? -1.0
                       : std::numeric_limits<double>::infinity();
    EXPECT_THROW(reorder_changed(f, wrong), std::invalid_argument) << "trial " << trial;
  }
}

}  // namespace
}  // namespace ebcs
