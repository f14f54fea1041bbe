// Benchmark (not a test): kept samples per second of the sampling stage (ebcs::sample_poses)
// at N = 200,000 for obj1..obj7 in the parallel-jaw gripper, with 1 and 2 worker threads
// (tbb::global_control), and for obj1 the ratios to the targets (200k kept samples in <= 2 s
// on 2 threads; 2-thread efficiency >= 90%) and to the paper's 74 s. Prints measurements and
// never asserts times.
// Usage: bench_sampling [samples=200000] [repeats=1] [radius_bound=support]
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "common/util/huge_pages.h"
#include "common/geometry/shape_io.h"
#include "stages/sample/sample_stage.h"
#include "support/test_support.h"

using namespace ebcs;

namespace {

double cpu_seconds() {  // CPU time of the whole process (all threads)
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Timing {
  double wall = 1e300;  // best wall time
  double cores = 0;     // CPU seconds / wall seconds of that run: < threads means contention
};

// Best wall time over `repeats` runs of sample_poses with `threads` workers.
Timing time_sampling(const PartFrame& part, const PreparedShape& gripper,
                     const SampleStageOptions& o, int threads, int repeats, SampleSet* out) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  Timing best;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    SampleSet s = sample_poses(part, gripper, o);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t < best.wall) best = {t, (cpu_seconds() - c0) / t};
    if (out) *out = std::move(s);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  ebcs::relaunch_with_huge_pages(argv);  // as the executables do (common/util/cli.h)
  const long samples = argc > 1 ? std::atol(argv[1]) : 200000;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  const std::string bound = argc > 3 ? argv[3] : "support";
  const std::string gripper_file = test::data_path("grippers/parallel_jaw_fig5.wkt");
  const PreparedShape gripper = prepare_shape(read_shape_file(gripper_file));
  std::printf(
      "sampling benchmark: N = %ld kept samples, gripper parallel_jaw_fig5, "
      "radius_bound %s, depth backend exact, best of %d, %u hardware threads\n",
      samples, bound.c_str(), repeats, std::thread::hardware_concurrency());
  std::printf("%-5s %6s %10s %9s %9s %13s %8s %10s %10s\n", "part", "pieces", "acceptance",
              "t1 [s]", "t2 [s]", "kept/s (2t)", "speedup", "efficiency", "cores(2t)");
  double obj1_t2 = 0, obj1_eff = 0;
  for (int k = 1; k <= 7; ++k) {
    const std::string name = "obj" + std::to_string(k);
    const std::string part_file = test::data_path("parts/" + name + ".wkt");
    const PartFrame part = make_part_frame(read_shape_file(part_file), std::nullopt);
    SampleStageOptions o;
    o.part_file = part_file;
    o.gripper_file = gripper_file;
    o.samples = samples;
    o.seed = 1;
    o.radius_bound = bound;
    SampleSet s1, s2;
    const Timing m1 = time_sampling(part, gripper, o, 1, repeats, &s1);
    const Timing m2 = time_sampling(part, gripper, o, 2, repeats, &s2);
    const double t1 = m1.wall, t2 = m2.wall;
    const bool same = s1.x == s2.x && s1.radius == s2.radius && s1.attempt == s2.attempt;
    const double speedup = t1 / t2, eff = speedup / 2;
    std::printf("%-5s %6zu %10.4f %9.3f %9.3f %13.0f %7.2fx %9.1f%% %10.2f%s\n", name.c_str(),
                part.shape.pieces.size(), s2.acceptance_rate, t1, t2, double(s2.size()) / t2,
                speedup, 100 * eff, m2.cores, same ? "" : "  (1- and 2-thread samples DIFFER)");
    if (k == 1) obj1_t2 = t2, obj1_eff = eff;
  }
  std::printf(
      "(t1, t2: seconds for N kept samples with 1 and 2 threads; speed-up t1/t2; "
      "efficiency = speed-up / 2; cores(2t) = CPU s / wall s of the 2-thread run: well "
      "below 2 means the machine was busy and the 2-thread figures understate)\n");
  const double scale = 200000.0 / double(samples);  // the targets are for 200k samples
  std::printf(
      "obj1 vs targets: %.3f s on 2 threads for %ld samples = %.2f of the 2 s target "
      "(<= 1 meets it); efficiency %.1f%% = %.2f of the 90%% target (>= 1 meets it)\n",
      obj1_t2, samples, obj1_t2 * scale / 2.0, 100 * obj1_eff, obj1_eff / 0.9);
  std::printf("obj1 vs the paper's 74 s for 200k samples: %.1fx faster\n",
              74.0 / (obj1_t2 * scale));
  return 0;
}
