// Benchmark (not a test): how the sampling rate depends on the part's vertex count (issue 14).
// A circle of radius 5 cut into 100, 1,000 and 20,000 vertices (one convex piece each) in the
// parallel-jaw gripper; kept samples per second of ebcs::sample_poses for each, side by side,
// and the 20,000-vertex rate over the 100-vertex one (target: within 3x, i.e. >= 0.33).
// Depths are computed on each large piece's 64-vertex inscribed stand-in, so the rate is
// bounded in the vertex count; only the poses the stand-ins cannot settle place the whole
// circle. Prints measurements and never asserts times.
// Usage: bench_depth_scaling [samples=20000] [threads=2]
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/geometry/shape_io.h"
#include "common/sampling/sampling.h"
#include "support/test_support.h"

using namespace ebcs;

int main(int argc, char** argv) {
  const long samples = argc > 1 ? std::atol(argv[1]) : 20000;
  const int threads = argc > 2 ? std::max(1, std::atoi(argv[2])) : 2;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const std::string gripper_file = test::data_path("grippers/parallel_jaw_fig5.wkt");
  const PreparedShape gripper = prepare_shape(read_shape_file(gripper_file));
  std::printf(
      "depth-scaling benchmark: circle part (radius 5) in parallel_jaw_fig5, N = %ld kept "
      "samples, %d threads, depth backend exact, radius bound support\n",
      samples, threads);
  std::printf("%9s %10s %10s %12s %10s\n", "vertices", "acceptance", "time [s]", "kept/s",
              "vs 100");
  double base = 0;
  for (int n : {100, 1000, 20000}) {
    Shape circle;
    circle.polygons.resize(1);
    for (int k = 0; k < n; ++k)
      circle.polygons[0].outer.push_back(
          {5 * std::cos(2 * M_PI * k / n), 5 * std::sin(2 * M_PI * k / n)});
    const PartFrame part = make_part_frame(circle, std::nullopt);
    SamplingOptions o;
    o.part_file = "circle" + std::to_string(n);
    o.gripper_file = gripper_file;
    o.samples = samples;
    o.seed = 1;
    const auto t0 = std::chrono::steady_clock::now();
    const SampleSet s = sample_poses(part, gripper, o);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = double(s.size()) / t;
    if (n == 100) base = rate;
    std::printf("%9d %10.4f %10.3f %12.0f %9.2fx\n", n, s.acceptance_rate, t, rate, rate / base);
  }
  std::printf(
      "(vs 100: the rate over the 100-vertex part's; the target is the 20,000-vertex part "
      "within 3x, i.e. >= 0.33x)\n");
  return 0;
}
