// Certified walls (common/cages/certified_walls.h): every edge and triangle they certify holds
// no collision-free pose (dense barycentric points, each tested with the exact checker), a
// complex of a thin-walled scene gets many, the filtration gives them +inf and stays a
// filtration, one and two threads certify the same simplices, and frame vertices (no sample)
// certify nothing. Pockets (tetrahedra outside A closed by triangles of A or certified ones):
// those certified hold no free pose either, and taking them out changes no cage of a finite
// level.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <memory>

#include "common/cages/cages.h"
#include "common/cages/certified_walls.h"
#include "common/persistence/persistence.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "support/sampled_scene.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

using P3 = std::array<double, 3>;

using Scene = test::SampledScene;

Scene make_scene(const std::string& scene, int64_t samples) {
  return test::sampled_scene("scenes/" + scene + "/part.wkt", "scenes/" + scene + "/gripper.wkt",
                             samples, 4);
}

// Barycentric grid points (n steps per side) of the simplex with these `count` corners (2 to
// 4) that are free.
int free_points(const Scene& s, const P3* v, int count, int n) {
  const double ts = s.complex.complex.theta_scale;
  int free = 0;
  const int nb = count >= 3 ? n : 0, nd = count == 4 ? n : 0;
  for (int a = 0; a <= n; ++a)
    for (int b = 0; b <= std::min(nb, n - a); ++b)
      for (int d = 0; d <= std::min(nd, n - a - b); ++d) {
        const double l[3] = {double(a) / n, double(b) / n, double(d) / n};
        P3 p = v[0];
        for (int j = 1; j < count; ++j)
          for (size_t k = 0; k < 3; ++k) p[k] += l[j - 1] * (v[j][k] - v[0][k]);
        free += !s.checker->in_collision(unlift(p, ts));
      }
  return free;
}

// The scenes the whole-simplex tests of the walls run on (the 0.05-thick cup and the cup, at
// 20,000 samples), each with its certified walls.
template <class F>
void on_cup_scenes(F&& fn) {
  for (const char* scene : {"thin-cup-0.05", "cup"}) {
    SCOPED_TRACE(scene);
    const Scene s = make_scene(scene, 20000);
    fn(s, certify_walls(s.complex.complex, *s.checker, s.rule));
  }
}

TEST(CertifiedWalls, CertifiedSimplicesHoldNoFreePose) {
  const Scene s = make_scene("thin-cup-0.05", 30000);
  const Complex& c = s.complex.complex;
  const WholeInCollision w = certify_walls(c, *s.checker, s.rule);
  ASSERT_EQ(w.edge.size(), c.num_edges());
  ASSERT_EQ(w.triangle.size(), c.num_triangles());
  EXPECT_GT(w.triangles, 1000) << "a thin-walled scene's complex has certified triangles";
  EXPECT_GT(w.edges, 1000);
  int tested = 0;
  for (size_t i = 0; i < c.num_triangles() && tested < 3000; i += 7) {
    if (!w.triangle[i]) continue;
    ++tested;
    P3 v[3];
    for (int k = 0; k < 3; ++k)
      v[k] = shifted_vertex_position(c, c.triangles[i][size_t(k)], c.triangle_shift[i][size_t(k)]);
    ASSERT_EQ(free_points(s, v, 3, 12), 0) << "certified triangle " << i << " holds a free pose";
    EXPECT_FALSE(c.triangle_in_alpha[i]) << "A's simplices are +inf already";
  }
  EXPECT_GT(tested, 100);
  tested = 0;
  for (size_t e = 0; e < c.num_edges() && tested < 3000; e += 5) {
    if (!w.edge[e]) continue;
    ++tested;
    P3 v[2];
    for (int k = 0; k < 2; ++k)
      v[k] = shifted_vertex_position(c, c.edges[e][size_t(k)], c.edge_shift[e][size_t(k)]);
    ASSERT_EQ(free_points(s, v, 2, 60), 0) << "certified edge " << e << " holds a free pose";
  }
  EXPECT_GT(tested, 100);
  // Frame vertices are free: no simplex with one is certified.
  for (size_t e = 0; e < c.num_edges(); ++e) {
    if (!w.edge[e]) continue;
    for (int32_t v : c.edges[e]) ASSERT_GE(c.vertex_sample[size_t(v)], 0);
  }
}

TEST(CertifiedWalls, FiltrationGivesThemInfinityAndThreadsDoNotMatter) {
  const Scene s = make_scene("thin-cup-0.05", 20000);
  const Complex& c = s.complex.complex;
  WholeInCollision one, two;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    one = certify_walls(c, *s.checker, s.rule);
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
    two = certify_walls(c, *s.checker, s.rule);
  }
  EXPECT_EQ(one.edge, two.edge);
  EXPECT_EQ(one.triangle, two.triangle);
  EXPECT_EQ(one.tetrahedron, two.tetrahedron);
  const Filtration plain = make_filtration(c, 90, 1);
  const Filtration walled = make_filtration(c, 90, 1, FiltrationValues::kCovered, &one);
  size_t raised = 0;
  for (int dim = 0; dim < 4; ++dim)
    for (size_t i = 0; i < plain.value[dim].size(); ++i) {
      // Values only rise (a certified simplex to +inf, then lowered to its faces).
      ASSERT_GE(walled.value[dim][i], plain.value[dim][i]) << "dim " << dim << " simplex " << i;
      raised += walled.value[dim][i] > plain.value[dim][i];
    }
  EXPECT_GT(raised, 0u);
  for (size_t i = 0; i < c.num_triangles(); ++i) {
    if (!one.triangle[i]) continue;
    double faces = kFullyCovered;
    for (int32_t e : c.triangle_edges[i]) faces = std::min(faces, walled.value[1][size_t(e)]);
    EXPECT_EQ(walled.value[2][i], faces) << "a certified triangle enters with its lowest edge";
  }
  // Still a filtration of this complex.
  EXPECT_NO_THROW(check_filtration_matches("walled", 0, walled, c));
}

TEST(CertifiedWalls, CertifiedPocketsHoldNoFreePoseAndAreClosed) {
  const Scene s = make_scene("thin-cup-0.05", 30000);
  const Complex& c = s.complex.complex;
  const WholeInCollision w = certify_walls(c, *s.checker, s.rule);
  ASSERT_EQ(w.tetrahedron.size(), c.num_tetrahedra());
  EXPECT_GT(w.tetrahedra, 1000) << "most tetrahedra closed by A and walls are certified";
  int tested = 0;
  for (size_t t = 0; t < c.num_tetrahedra(); ++t) {
    if (!w.tetrahedron[t]) continue;
    EXPECT_FALSE(c.tetrahedron_in_alpha[t]);
    // Only pockets: every triangle in A or certified.
    for (const int32_t f : c.tetrahedron_triangles[t])
      ASSERT_TRUE(c.triangle_in_alpha[size_t(f)] || w.triangle[size_t(f)]) << "tetrahedron " << t;
    if (t % 5 != 0 || tested >= 1500) continue;
    ++tested;
    P3 v[4];
    for (int k = 0; k < 4; ++k)
      v[k] =
          shifted_vertex_position(c, c.tetrahedra[t][size_t(k)], c.tetrahedron_shift[t][size_t(k)]);
    ASSERT_EQ(free_points(s, v, 4, 8), 0) << "certified tetrahedron " << t << " holds a free pose";
  }
  EXPECT_GT(tested, 100);
}

// With and without the pockets certified: the same cages of a finite level (pose, energy,
// escape event, void), and fewer voids born at +inf. Fails if certifying reached beyond the
// pockets (a finite cell's value would change the sweep) or certified none.
TEST(CertifiedWalls, PocketsChangeNoCageOfAFiniteLevel) {
  on_cup_scenes([](const Scene& s, const WholeInCollision& with) {
    const Complex& c = s.complex.complex;
    WholeInCollision without = with;
    without.tetrahedron.clear();
    ASSERT_GT(with.tetrahedra, 0);
    CageOptions co;
    co.min_energy = -std::numeric_limits<double>::infinity();
    co.descend = false;
    size_t born_inf[2] = {0, 0};
    std::vector<Cage> finite[2];
    for (int k = 0; k < 2; ++k) {
      const Filtration f =
          make_filtration(c, 90, 1, FiltrationValues::kCovered, k == 0 ? &with : &without);
      const PersistenceResult r = union_find_persistence(c, f, PersistencePairs::kPositive);
      for (const PersistencePair& p : r.pairs) born_inf[k] += p.birth == kFullyCovered;
      for (const Cage& cg : extract_cages(c, f, r, *s.checker, co).cages)
        if (std::isfinite(cg.escape_level)) finite[k].push_back(cg);
    }
    EXPECT_LT(born_inf[0] + size_t(with.tetrahedra) / 2, born_inf[1]);
    ASSERT_EQ(finite[0].size(), finite[1].size());
    ASSERT_FALSE(finite[0].empty());
    for (size_t i = 0; i < finite[0].size(); ++i) {
      EXPECT_EQ(finite[0][i].tetrahedron, finite[1][i].tetrahedron);
      EXPECT_EQ(finite[0][i].escape_energy, finite[1][i].escape_energy);
      EXPECT_EQ(finite[0][i].escape_event, finite[1][i].escape_event);
      EXPECT_EQ(finite[0][i].void_tetrahedra, finite[1][i].void_tetrahedra);
    }
  });
}

// The finite candidates (made once per complex) are the simplices that A and the walls leave
// open: every other simplex is +inf in every direction, and make_filtration from the
// candidates gives each direction's values and order to the bit as it does without them (and
// as a whole sort does). Fails if a candidate is left out (a finite value would go missing),
// if the closure is taken too far or not at all, or if candidates made for other walls or
// another value rule are taken.
TEST(FiniteCandidates, AreWhatAAndTheWallsLeaveOpen) {
  on_cup_scenes([](const Scene& s, const WholeInCollision& walls) {
    const Complex& c = s.complex.complex;
    const FiniteCandidates cand = finite_candidates(c, &walls);
    // The closure by its definition, dimension by dimension.
    std::vector<uint8_t> closed[4];
    closed[0] = c.vertex_in_alpha;
    const std::vector<uint8_t>* whole[4] = {nullptr, &walls.edge, &walls.triangle,
                                            &walls.tetrahedron};
    const std::vector<uint8_t>* in_alpha[4] = {nullptr, &c.edge_in_alpha, &c.triangle_in_alpha,
                                               &c.tetrahedron_in_alpha};
    size_t closed_whole = 0;
    for (int d = 1; d < 4; ++d) {
      const size_t n = in_alpha[d]->size();
      closed[d].assign(n, 0);
      std::vector<int32_t> open;
      for (size_t i = 0; i < n; ++i) {
        std::vector<int32_t> faces;
        if (d == 1) faces = {c.edges[i][0], c.edges[i][1]};
        if (d == 2) faces.assign(c.triangle_edges[i].begin(), c.triangle_edges[i].end());
        if (d == 3)
          faces.assign(c.tetrahedron_triangles[i].begin(), c.tetrahedron_triangles[i].end());
        bool all = true;
        for (const int32_t u : faces) all = all && closed[d - 1][size_t(u)];
        closed[d][i] = (*in_alpha[d])[i] || ((*whole[d])[i] && all);
        closed_whole += !(*in_alpha[d])[i] && closed[d][i];
        if (!closed[d][i]) open.push_back(int32_t(i));
      }
      EXPECT_EQ(cand.open[d], open) << "dimension " << d;
    }
    EXPECT_GT(closed_whole, 100u);
    for (const double angle : {0.0, 45.0, 90.0, 200.0, 300.0}) {
      const Filtration own = make_filtration(c, angle, 1, FiltrationValues::kCovered, &walls);
      const Filtration from =
          make_filtration(c, angle, 1, FiltrationValues::kCovered, &walls, &cand);
      for (int d = 0; d < 4; ++d) ASSERT_EQ(own.value[d], from.value[d]) << angle;
      ASSERT_EQ(own.order, from.order) << angle;
      Filtration sorted = own;
      sort_filtration(sorted);
      ASSERT_EQ(sorted.order, own.order) << angle;
      for (int d = 1; d < 4; ++d)
        for (size_t i = 0; i < closed[d].size(); ++i) {
          if (closed[d][i]) {
            ASSERT_EQ(own.value[d][i], kFullyCovered) << angle << " " << d;
          }
        }
    }
    // Made for other walls, or taken by a rule that takes no walls: refused.
    WholeInCollision other = walls;
    EXPECT_THROW(make_filtration(c, 90, 1, FiltrationValues::kCovered, &other, &cand),
                 std::invalid_argument);
    EXPECT_THROW(make_filtration(c, 90, 1, FiltrationValues::kBallAware, &walls, &cand),
                 std::invalid_argument);
    const FiniteCandidates none = finite_candidates(c, nullptr);
    EXPECT_NO_THROW(make_filtration(c, 90, 1, FiltrationValues::kBallAware, &walls, &none));
    FiniteCandidates smaller = cand;
    --smaller.counts[3];
    EXPECT_THROW(make_filtration(c, 90, 1, FiltrationValues::kCovered, &walls, &smaller),
                 std::invalid_argument);
  });
}

}  // namespace
}  // namespace ebcs
