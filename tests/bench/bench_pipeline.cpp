// Pipeline benchmark (not a test: prints figures and ratios measured side by side in one run,
// never asserts times).
//   (a) triangulation stage vs bare CGAL regular triangulation of the same lifted weighted
//       points, obj1 in the parallel jaw (target <= 2x), and peak RSS (target <= 1 GB);
//   (b) one direction end to end for obj1..obj7 in the parallel jaw, per-stage times
//       (paper: ~170 s single-threaded at s = 200k; target <= 5 s on 2 cores);
//   (c) persistence: union-find vs PHAT twist on the same filtration (target >= 10x);
//   (d) push with M = 5 directions vs one direction, total time, best of 3 each (target <= 1.4x);
//   (e) `ebcs-synthesize` as a cold process (the executable, one direction, every file
//       written) vs bare CGAL regular triangulation of the same samples, obj1 (target <= 2.5x);
//       also without escape carving (--carve-cages 0) and with one refinement round.
// Usage: bench_pipeline [samples=200000] [parts=obj1,...,obj7] [sections=abcde]
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/util/huge_pages.h"
#include "common/complex/padded_triangulation.h"
#include "common/geometry/shape_io.h"
#include "common/io/complex_file.h"
#include "common/lift/lift.h"
#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"
#include "pipelines/synthesize/synthesize.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"
#include "support/test_support.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// User + system CPU seconds of the children waited for so far.
double children_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: kilobytes
}

std::string part_path(const std::string& n) { return ebcs::test::data_path("parts/" + n + ".wkt"); }
std::string jaw_path() { return ebcs::test::data_path("grippers/parallel_jaw_fig5.wkt"); }

struct TempDir {
  std::string path;
  TempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "ebcs-bench-XXXXXX").string();
    if (!mkdtemp(t.data())) std::abort();
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

double get(const std::map<std::string, double>& m, const std::string& k) {
  auto it = m.find(k);
  return it == m.end() ? 0.0 : it->second;
}

ebcs::SynthesizeResult synth(const std::string& part, int64_t n, const std::string& out,
                             const std::string& mode) {
  ebcs::SynthesizeOptions o;
  o.part_file = part_path(part);
  o.gripper_file = jaw_path();
  o.out_dir = out;
  o.samples = n;
  o.mode = ebcs::parse_force_mode(mode);
  o.force = true;
  return ebcs::run_synthesis(o);
}

}  // namespace

int main(int argc, char** argv) {
  ebcs::relaunch_with_huge_pages(argv);  // as the executables do (common/util/cli.h)
  using namespace ebcs;
  const int64_t n = argc > 1 ? std::atoll(argv[1]) : 200000;
  std::vector<std::string> parts;
  {
    std::stringstream ss(argc > 2 ? argv[2] : "obj1,obj2,obj3,obj4,obj5,obj6,obj7");
    for (std::string p; std::getline(ss, p, ',');) parts.push_back(p);
  }
  const std::string sections = argc > 3 ? argv[3] : "abcde";
  const int threads =
      int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  std::printf("bench_pipeline: s = %lld samples, %d threads, parallel-jaw gripper\n", (long long)n,
              threads);

  ComplexFile obj1_complex;  // from (a), reused by (c)
  double obj1_bare = 0;      // bare CGAL regular triangulation of obj1's samples, from (a) or (e)
  if (sections.find('a') != std::string::npos || sections.find('c') != std::string::npos) {
    SampleStageOptions so;
    so.part_file = part_path("obj1");
    so.gripper_file = jaw_path();
    so.samples = n;
    auto t0 = Clock::now();
    const SampleSet s = run_sample_stage(so);
    const double t_sample = since(t0);
    const double rss_after_sampling = peak_rss_mb();
    // Best of three, for both (the first run also pays for the allocator's and TBB's warm-up,
    // and this machine is shared).
    double t_stage = 1e300;
    for (int rep = 0; rep < 3; ++rep) {
      obj1_complex = ComplexFile();
      t0 = Clock::now();
      obj1_complex = run_triangulate_stage(s, TriangulateStageOptions{});
      t_stage = std::min(t_stage, since(t0));
    }
    const double rss_after_stage = peak_rss_mb();
    if (sections.find('a') != std::string::npos) {
      // The same stage on one thread (issue 29: its CPU time at most 2.5x the bare
      // triangulation, which is sequential), best of three, with its steps.
      double t_one = 1e300;
      std::map<std::string, double> one_steps;
      {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        for (int rep = 0; rep < 3; ++rep) {
          t0 = Clock::now();
          ComplexFile c1 = run_triangulate_stage(s, TriangulateStageOptions{});
          const double t = since(t0);
          if (t < t_one) t_one = t, one_steps = c1.timings;
        }
      }
      std::vector<std::array<double, 3>> pos(s.size());
      std::vector<double> w(s.size());
      for (size_t i = 0; i < s.size(); ++i) {
        pos[i] = lift(Pose{s.x[i], s.y[i], s.theta[i]}, s.params.theta_scale);
        w[i] = s.radius[i] * s.radius[i];
      }
      double t_bare = 1e300;
      int64_t cells = 0;
      for (int rep = 0; rep < 3; ++rep) {
        t0 = Clock::now();
        cells = bare_regular_triangulation(pos, w);
        t_bare = std::min(t_bare, since(t0));
      }
      const Complex& c = obj1_complex.complex;
      std::printf("\n(a) triangulation, obj1, s = %lld (sampling took %.2f s)\n", (long long)n,
                  t_sample);
      std::printf(
          "    triangulation stage   %8.2f s   best of 3 (V %zu, E %zu, F %zu, T %zu; padding "
          "%.3g; hidden %lld)\n",
          t_stage, c.num_vertices(), c.num_edges(), c.num_triangles(), c.num_tetrahedra(),
          obj1_complex.padding, (long long)obj1_complex.hidden_samples);
      for (const auto& [k, v] : obj1_complex.timings)
        std::printf("        %-22s %8.3f s\n", k.c_str(), v);
      std::printf(
          "    bare CGAL regular     %8.2f s   best of 3 (%lld finite cells, no copies, no alpha "
          "shape)\n",
          t_bare, (long long)cells);
      obj1_bare = t_bare;
      std::printf("    ratio stage / bare    %8.2f x   (target <= 2x)\n", t_stage / t_bare);
      std::printf("    the stage on one thread %6.2f s   best of 3: %.2f x bare (target <= 2.5x)\n",
                  t_one, t_one / t_bare);
      for (const auto& [k, v] : one_steps) std::printf("        %-22s %8.3f s\n", k.c_str(), v);
      std::printf(
          "    peak RSS              %8.0f MB  after sampling %.0f MB, after the stage %.0f MB "
          "(target <= 1024 MB)\n",
          peak_rss_mb(), rss_after_sampling, rss_after_stage);
    }
  }

  if (sections.find('c') != std::string::npos) {
    const Complex& c = obj1_complex.complex;
    auto t0 = Clock::now();
    const Filtration f = make_filtration(c, 90, 1.0);
    const double t_f = since(t0);
    t0 = Clock::now();
    const PersistenceResult uf = union_find_persistence(c, f);
    const double t_uf = since(t0);
    t0 = Clock::now();
    PersistenceResult ph;
    ph.pairs = phat_pairs(c, f);
    const double t_ph = since(t0);
    std::printf(
        "\n(c) persistence, obj1, s = %lld, direction 90 (%zu simplices; filtration %.3f s)\n",
        (long long)n, f.order.size(), t_f);
    std::printf("    union-find            %8.3f s   (%zu pairs, with the void structure)\n", t_uf,
                uf.pairs.size());
    std::printf("    PHAT twist            %8.3f s   (%zu pairs)%s\n", t_ph, ph.pairs.size(),
                uf.pairs == ph.pairs ? "" : "  PAIRS DIFFER");
    std::printf("    speed-up              %8.1f x   (target >= 10x)\n", t_ph / t_uf);
  }
  obj1_complex = ComplexFile();

  if (sections.find('b') != std::string::npos) {
    std::printf(
        "\n(b) one direction end to end, s = %lld, %d threads (paper: ~170 s single-threaded; "
        "target <= 5 s)\n",
        (long long)n, threads);
    std::printf("    %-6s %9s %9s %9s %9s %9s %9s %7s %9s\n", "part", "sampling", "triang.",
                "filtr.", "persist.", "total", "best", "cages", "RSS MB");
    double sum = 0;
    for (const std::string& p : parts) {
      TempDir dir;
      const auto t0 = Clock::now();
      const SynthesizeResult r = synth(p, n, dir.path, "gravity");
      const double wall = since(t0);
      sum += wall;
      const DirectionCages& d = r.cages.directions.at(0);
      std::printf("    %-6s %9.2f %9.2f %9.2f %9.2f %9.2f %9.4g %7zu %9.0f\n", p.c_str(),
                  get(r.timings, "sampling"), get(r.timings, "triangulation"),
                  get(r.timings, "filtration"), get(r.timings, "persistence"), wall,
                  d.cages.empty() ? 0.0 : d.cages[0].escape_energy, d.cages.size(), peak_rss_mb());
      std::fflush(stdout);
    }
    std::printf(
        "    mean %.2f s per part; paper 170 s -> %.0fx faster; target 5 s -> %.2fx of it\n",
        sum / parts.size(), 170 / (sum / parts.size()), (sum / parts.size()) / 5);
  }

  if (sections.find('d') != std::string::npos) {
    // Best of three for each, one after the other (this machine is shared: single runs of
    // either varied by 25%).
    double t1 = 1e300, t5 = 1e300;
    SynthesizeResult r;
    for (int rep = 0; rep < 3; ++rep) {
      TempDir d1, d5;
      auto t0 = Clock::now();
      synth("obj1", n, d1.path, "gravity");
      t1 = std::min(t1, since(t0));
      t0 = Clock::now();
      SynthesizeResult r5 = synth("obj1", n, d5.path, "push");
      const double t = since(t0);
      if (t < t5) t5 = t, r = std::move(r5);
    }
    std::printf(
        "\n(d) push, obj1, s = %lld: M = 5 directions %.2f s (filtration %.2f, persistence %.2f "
        "summed over directions) vs one direction %.2f s, best of 3 each: %.2fx (target <= "
        "1.4x)\n",
        (long long)n, t5, get(r.timings, "filtration"), get(r.timings, "persistence"), t1,
        t5 / t1);
    std::printf("    ranking:");
    for (size_t k : r.ranking) {
      const DirectionCages& d = r.cages.directions[k];
      std::printf(" %g (%s)", d.angle_deg,
                  d.cages.empty() ? "none" : std::to_string(d.cages[0].escape_energy).c_str());
    }
    std::printf("\n");
  }
  if (sections.find('e') != std::string::npos) {
    if (obj1_bare == 0) {
      SampleStageOptions so;
      so.part_file = part_path("obj1");
      so.gripper_file = jaw_path();
      so.samples = n;
      const SampleSet s = run_sample_stage(so);
      std::vector<std::array<double, 3>> pos(s.size());
      std::vector<double> w(s.size());
      for (size_t i = 0; i < s.size(); ++i) {
        pos[i] = lift(Pose{s.x[i], s.y[i], s.theta[i]}, s.params.theta_scale);
        w[i] = s.radius[i] * s.radius[i];
      }
      obj1_bare = 1e300;
      for (int rep = 0; rep < 3; ++rep) {
        const auto t0 = Clock::now();
        bare_regular_triangulation(pos, w);
        obj1_bare = std::min(obj1_bare, since(t0));
      }
    }
    // Best of three cold processes, each into a fresh folder (nothing to reuse): uniform
    // sampling (--refine 0, the paper's method, what the target was set for; the default from
    // 150,000 samples) and one round of adaptive refinement (which builds a complex of 60% of
    // the samples first).
    const std::string exe = std::string(EBCS_BIN_DIR) + "/ebcs-synthesize";
    std::printf(
        "\n(e) ebcs-synthesize cold process, obj1, s = %lld, one direction, every file written\n",
        (long long)n);
    // Also uniform without escape carving (--carve-cages 0), to show what carving costs.
    struct Variant {
      const char* refine;
      const char* extra;
    };
    for (const Variant& variant : {Variant{"0", ""}, Variant{"0", " --carve-cages 0"},
                                   Variant{"1", ""}}) {
      const char* refine = variant.refine;
      const bool plain = *variant.extra != 0;
      double t_cold = 1e300, cpu_cold = 0;
      int rc = 0;
      uintmax_t bytes = 0;
      for (int rep = 0; rep < 3; ++rep) {
        TempDir dir;
        const std::string cmd = "'" + exe + "' -q --part '" + part_path("obj1") + "' --gripper '" +
                                jaw_path() + "' --samples " + std::to_string(n) +
                                (*refine ? std::string(" --refine ") + refine : std::string()) +
                                variant.extra + " --out '" + dir.path + "/out' >/dev/null";
        const double cpu0 = children_cpu_seconds();
        const auto t0 = Clock::now();
        rc = std::system(cmd.c_str());
        const double t = since(t0);
        const double cpu = children_cpu_seconds() - cpu0;
        if (rc != 0) break;
        if (t < t_cold) t_cold = t, cpu_cold = cpu;
        bytes = 0;
        for (const auto& f : std::filesystem::recursive_directory_iterator(dir.path + "/out"))
          if (f.is_regular_file()) bytes += f.file_size();
      }
      const bool uniform = std::string(refine) == "0";
      if (rc != 0) {
        std::printf("    ebcs-synthesize --refine %s failed (status %d): %s\n",
                    *refine ? refine : "(default)", rc, exe.c_str());
        continue;
      }
      const bool is_default = std::atoi(refine) == default_refine_rounds(n) && !plain;
      std::printf("    ebcs-synthesize --refine %s%s  %6.2f s   best of 3 (%.0f MB written)%s\n",
                  refine, variant.extra, t_cold, bytes / 1e6, is_default ? " (the default)" : "");
      // The CPU time shows what the wall time could at best become on these cores: the
      // pipeline's work divided among them (the bare triangulation runs on one).
      std::printf("    its CPU time          %8.2f s   user + system, all threads: at least %.2f s "
                  "of wall time on %d cores (%.2f x bare)\n",
                  cpu_cold, cpu_cold / threads, threads, cpu_cold / threads / obj1_bare);
      std::printf("    ratio process / bare  %8.2f x   %s\n", t_cold / obj1_bare,
                  !uniform ? "(refined: one more triangulation per round)"
                  : plain  ? "(no escape carving)"
                           : "(target <= 2.5x)");
    }
    std::printf("    bare CGAL regular     %8.2f s   best of 3\n", obj1_bare);
  }
  std::printf("\npeak RSS of the whole run: %.0f MB\n", peak_rss_mb());
  return 0;
}
