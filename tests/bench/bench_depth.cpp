// Benchmark (not a test): poses per second of CollisionChecker::penetration_depth with the
// "exact" and "libccd" backends on colliding poses of obj1..obj7 against the parallel-jaw
// gripper, single thread; plus in_collision on uniform poses (the sampling loop's mix).
// Usage: bench_depth [seconds_per_measurement=0.5]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "common/util/huge_pages.h"
#include "common/collision/collision_checker.h"
#include "common/geometry/shape_io.h"
#include "support/test_support.h"

using namespace ebcs;

namespace {

volatile double g_sink = 0;

// Runs f over the poses repeatedly for about `seconds`; returns poses per second.
template <class F>
double rate(const std::vector<Pose>& poses, double seconds, F&& f) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  size_t n = 0;
  double acc = 0;
  do {
    for (const Pose& q : poses) acc += f(q);
    n += poses.size();
  } while (std::chrono::duration<double>(clock::now() - t0).count() < seconds);
  g_sink = g_sink + acc;
  return n / std::chrono::duration<double>(clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  ebcs::relaunch_with_huge_pages(argv);  // as the executables do (common/util/cli.h)
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.5;
  const PreparedShape gripper =
      prepare_shape(read_shape_file(test::data_path("grippers/parallel_jaw_fig5.wkt")));
  std::printf("gripper parallel_jaw_fig5: %zu pieces\n", gripper.pieces.size());
  std::printf("%-5s %6s %7s %14s %14s %8s %16s\n", "part", "pieces", "verts", "exact/s", "libccd/s",
              "ratio", "in_collision/s");
  for (int k = 1; k <= 7; ++k) {
    const std::string name = "obj" + std::to_string(k);
    const PartFrame pf =
        make_part_frame(read_shape_file(test::data_path("parts/" + name + ".wkt")), std::nullopt);
    size_t verts = 0;
    for (const ConvexPiece& p : pf.shape.pieces) verts += p.vertices.size();
    const CollisionChecker exact(pf.shape.pieces, gripper.pieces, "exact");
    const CollisionChecker ccd(pf.shape.pieces, gripper.pieces, "libccd");

    // Uniform poses in the paper's box (half-width diam(G) + diam(O) around the gripper) and
    // the colliding subset of them.
    std::mt19937_64 rng(k);
    const BBox& gb = gripper.box;
    const double half = std::hypot(gb.xmax - gb.xmin, gb.ymax - gb.ymin) + 2 * pf.rho;
    const double cx = 0.5 * (gb.xmin + gb.xmax), cy = 0.5 * (gb.ymin + gb.ymax);
    std::uniform_real_distribution<double> u(-1, 1), ut(0, 2 * M_PI);
    std::vector<Pose> uniform, colliding;
    while (colliding.size() < 20000) {
      const Pose q{cx + half * u(rng), cy + half * u(rng), ut(rng)};
      if (uniform.size() < 200000) uniform.push_back(q);
      if (exact.in_collision(q)) colliding.push_back(q);
    }
    const double re =
        rate(colliding, seconds, [&](const Pose& q) { return exact.penetration_depth(q); });
    const double rc =
        rate(colliding, seconds, [&](const Pose& q) { return ccd.penetration_depth(q); });
    const double ri =
        rate(uniform, seconds, [&](const Pose& q) { return exact.in_collision(q) ? 1.0 : 0.0; });
    std::printf("%-5s %6zu %7zu %14.0f %14.0f %7.1fx %16.0f\n", name.c_str(),
                pf.shape.pieces.size(), verts, re, rc, re / rc, ri);
  }
  std::printf(
      "(colliding poses: penetration_depth per second, one thread; ratio = exact/libccd;"
      " in_collision on uniform poses in the sampling box)\n");
  return 0;
}
