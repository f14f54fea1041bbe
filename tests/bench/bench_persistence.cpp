// Micro-benchmark (not a test): make_filtration, the union-find engine and PHAT's twist
// reduction on the Delaunay complex of random points (about 29 simplices per point; the
// default 35,000 points give about 1M simplices).
//   bench_persistence [num_points = 35000] [repeats = 3]
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "common/util/huge_pages.h"
#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"
#include "support/synthetic_complex.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class F>
double best_of(int repeats, F&& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  ebcs::relaunch_with_huge_pages(argv);  // as the executables do (common/util/cli.h)
  using namespace ebcs;
  const size_t n = argc > 1 ? size_t(std::atol(argv[1])) : 35000;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;

  auto t0 = std::chrono::steady_clock::now();
  Complex c = test::complex_from_points(test::random_points(n, 12345));
  // A: the full subcomplex on 30% of the vertices, which leaves many voids.
  std::vector<uint8_t> marked(c.num_vertices());
  std::mt19937_64 rng(7);
  for (auto& m : marked) m = rng() % 100 < 30;
  test::set_alpha_full_subcomplex(c, marked);
  const size_t total = c.num_vertices() + c.num_edges() + c.num_triangles() + c.num_tetrahedra();
  std::printf("complex: %zu points, %zu simplices (V %zu, E %zu, F %zu, T %zu), built in %.2f s\n",
              n, total, c.num_vertices(), c.num_edges(), c.num_triangles(), c.num_tetrahedra(),
              seconds_since(t0));

  Filtration f;
  const double t_filt = best_of(repeats, [&] { f = make_filtration(c, 90, 1.0); });
  double t_filt1;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    t_filt1 = best_of(repeats, [&] { f = make_filtration(c, 90, 1.0); });
  }
  std::printf("make_filtration: %.4f s (all threads), %.4f s (1 thread)\n", t_filt, t_filt1);

  PersistenceResult uf, ph;
  const double t_uf = best_of(repeats, [&] { uf = union_find_persistence(c, f); });
  PersistenceResult positive;
  const double t_pos = best_of(
      repeats, [&] { positive = union_find_persistence(c, f, PersistencePairs::kPositive); });
  const double t_ph = best_of(std::min(repeats, 2), [&] { ph.pairs = phat_pairs(c, f); });
  const bool same = uf.pairs == ph.pairs;
  size_t persistent = 0;
  for (const auto& p : uf.pairs) persistent += p.birth > p.death;
  std::printf("union-find: %.4f s, %zu pairs (%zu with persistence > 0), %zu void entries\n", t_uf,
              uf.pairs.size(), persistent, uf.voids.void_tetrahedra.size());
  std::printf("union-find, positive pairs only (as the pipeline runs it): %.4f s, %zu pairs\n",
              t_pos, positive.pairs.size());
  std::printf("phat twist: %.4f s, %zu pairs\n", t_ph, ph.pairs.size());
  std::printf("ratio phat / union-find: %.1fx; pairs identical: %s\n", t_ph / t_uf,
              same ? "yes" : "NO");
  return same ? 0 : 1;
}
