// ebcs-synthesize and the stages end to end: the analytic scenes (escape energies never above
// the true value), stage-by-stage equality with the driver, thread-count independence, reuse
// (and its refusal after --force, a changed parameter, or SIGKILL at several points), push
// mode, complete cages in a four-finger gripper, PHAT == union-find, and bad inputs.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/io/hdf5_file.h"
#include "common/io/samples_file.h"
#include "common/util/errors.h"
#include "pipelines/synthesize/synthesize.h"
#include "support/complex_compare.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string bin(const std::string& exe) { return test::bin_path(exe); }
std::string part(const std::string& name) { return test::data_path("parts/" + name + ".wkt"); }
std::string gripper(const std::string& name) {
  return test::data_path("grippers/" + name + ".wkt");
}
std::string obj1() { return part("obj1"); }
std::string jaw() { return gripper("parallel_jaw_fig5"); }

// ---------------------------------------------------------------------------------------
// Comparisons.

void expect_same_complex(const ComplexFile& fa, const ComplexFile& fb) {
  test::expect_same_complex(fa.complex, fb.complex);
  EXPECT_EQ(fa.samples_content_sha256, fb.samples_content_sha256);
  EXPECT_EQ(complex_content_sha256(fa), complex_content_sha256(fb));
}

void expect_same_filtration(const Filtration& a, const Filtration& b) {
  EXPECT_EQ(a.angle_deg, b.angle_deg);
  EXPECT_EQ(a.force, b.force);
  for (int d = 0; d < 4; ++d) EXPECT_TRUE(a.value[d] == b.value[d]) << "value[" << d << "]";
  EXPECT_TRUE(a.order == b.order) << "order";
}

void expect_same_cage(const Cage& a, const Cage& b) {
  EXPECT_EQ(a.pair, b.pair);
  EXPECT_EQ(a.tetrahedron, b.tetrahedron);
  EXPECT_EQ(a.pose.x, b.pose.x);
  EXPECT_EQ(a.pose.y, b.pose.y);
  EXPECT_EQ(a.pose.theta, b.pose.theta);
  EXPECT_EQ(a.potential, b.potential);
  EXPECT_EQ(a.escape_level, b.escape_level);
  EXPECT_EQ(a.escape_energy, b.escape_energy);
  EXPECT_EQ(a.paper_energy, b.paper_energy);
  EXPECT_EQ(a.void_tetrahedra, b.void_tetrahedra);
  EXPECT_EQ(a.void_volume, b.void_volume);
  EXPECT_EQ(a.reachable, b.reachable);
}

void expect_same_direction(const DirectionCages& a, const DirectionCages& b) {
  EXPECT_EQ(a.angle_deg, b.angle_deg);
  EXPECT_EQ(a.force, b.force);
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (size_t i = 0; i < a.pairs.size(); ++i) {
    EXPECT_TRUE(a.pairs[i] == b.pairs[i]) << "pair " << i;
    EXPECT_EQ(a.pairs[i].birth, b.pairs[i].birth) << "pair " << i;
    EXPECT_EQ(a.pairs[i].death, b.pairs[i].death) << "pair " << i;
  }
  EXPECT_TRUE(a.status == b.status) << "pair status";
  ASSERT_EQ(a.cages.size(), b.cages.size());
  for (size_t i = 0; i < a.cages.size(); ++i) {
    SCOPED_TRACE(testing::Message() << "cage " << i);
    expect_same_cage(a.cages[i], b.cages[i]);
  }
}

void expect_same_cages_file(const CagesFile& a, const CagesFile& b) {
  EXPECT_EQ(a.filtration_content_sha256, b.filtration_content_sha256);
  ASSERT_EQ(a.directions.size(), b.directions.size());
  for (size_t k = 0; k < a.directions.size(); ++k)
    expect_same_direction(a.directions[k], b.directions[k]);
}

// The folder's per-direction cages files, in direction order.
std::vector<CagesFile> read_run_cages(const std::string& dir, size_t m) {
  std::vector<CagesFile> out;
  for (size_t k = 0; k < m; ++k)
    out.push_back(read_cages(dir + "/cages-" + std::to_string(k) + ".h5"));
  return out;
}

void expect_same_run(const std::string& a, const std::string& b, size_t m) {
  expect_same_complex(read_complex(a + "/complex.h5"), read_complex(b + "/complex.h5"));
  for (size_t k = 0; k < m; ++k) {
    SCOPED_TRACE(testing::Message() << "direction " << k);
    const std::string f = "/filtration-" + std::to_string(k) + ".h5";
    const FiltrationFile fa = read_filtration(a + f), fb = read_filtration(b + f);
    ASSERT_EQ(fa.directions.size(), 1u);
    ASSERT_EQ(fb.directions.size(), 1u);
    expect_same_filtration(fa.directions[0], fb.directions[0]);
    const std::string c = "/cages-" + std::to_string(k) + ".h5";
    expect_same_cages_file(read_cages(a + c), read_cages(b + c));
  }
  EXPECT_EQ(test::read_file(a + "/cages.csv"), test::read_file(b + "/cages.csv"));
}

// The stages of the "reused" object of summary.json as text, e.g. {"complex": true, ...}
// (keys in order; the per-direction list, if any, left out).
std::string reused_of(const std::string& dir) {
  const auto s = nlohmann::json::parse(test::read_file(dir + "/summary.json"));
  std::string out = "{";
  for (const char* k : {"complex", "filtration", "persistence", "samples"})
    out += std::string(out.size() > 1 ? ", " : "") + "\"" + k +
           "\": " + (s.at("reused").at(k).get<bool>() ? "true" : "false");
  return out + "}";
}
std::string all_reused(bool v) {
  const char* t = v ? "true" : "false";
  return std::string("{\"complex\": ") + t + ", \"filtration\": " + t + ", \"persistence\": " + t +
         ", \"samples\": " + t + "}";
}

test::CommandResult synthesize(const std::string& args) {
  return test::run_command(bin("ebcs-synthesize") + " -q " + args);
}

std::string obj1_jaw_args(const std::string& out, int64_t n, int seed = 1) {
  return "-p " + obj1() + " -g " + jaw() + " -n " + std::to_string(n) + " --seed " +
         std::to_string(seed) + " -o " + out;
}

// ---------------------------------------------------------------------------------------
// The analytic scenes of data/scenes (scene.toml holds each true escape energy).

DirectionCages run_scene(const std::string& scene, int64_t samples, const std::string& out,
                         uint64_t seed = SynthesizeOptions().seed) {
  SynthesizeOptions o;
  o.seed = seed;
  o.part_file = test::data_path("scenes/" + scene + "/part.wkt");
  o.gripper_file = test::data_path("scenes/" + scene + "/gripper.wkt");
  o.out_dir = out;
  o.samples = samples;
  o.direction = 90;
  SynthesizeResult r = run_synthesis(o);
  EXPECT_EQ(r.cages.directions.size(), 1u);
  return r.cages.directions.at(0);
}

void check_cup(const std::string& scene, double truth) {
  test::TempDir dir;
  const DirectionCages d = run_scene(scene, 50000, dir.path());
  ASSERT_FALSE(d.cages.empty()) << scene << ": no cage at all";
  for (const Cage& c : d.cages) {
    // Every reported cage is a lower bound of the true escape energy at its pose, which is at
    // most the scene's best (truth) for any pose: no cage may exceed it.
    EXPECT_LE(c.escape_energy, truth * (1 + 1e-12))
        << "ESCAPE ENERGY ABOVE THE TRUE VALUE in " << scene << " at (" << c.pose.x << ", "
        << c.pose.y << ", " << c.pose.theta << ")";
    EXPECT_LE(c.paper_energy, c.escape_energy);
  }
  const double best = d.cages[0].escape_energy;
  std::printf("[scene %s] best escape energy %.6g, true %.6g, ratio %.4f (target >= 0.9)\n",
              scene.c_str(), best, truth, best / truth);
  testing::Test::RecordProperty("ratio", std::to_string(best / truth));
  EXPECT_GE(best / truth, 0.8) << scene;
}

TEST(Scenes, Cup) { check_cup("cup", 3.5); }
TEST(Scenes, CupLowWall) { check_cup("cup-low-wall", 2.5); }

// The thin stick in the thin-walled cup (scene.toml: 3.5): small balls everywhere, so uniform
// samples leave every void open (no cage at 200,000); the first round draws near its thin
// walls and toward the collision boundary (refined_sampling.h), and with the certified walls
// the cage closes at 50,000 (measured: 3.4978). Every cage it reports stays under the truth.
TEST(Scenes, StickCupRefinesTowardTheBoundaryAndStaysABound) {
  test::TempDir dir;
  const DirectionCages d = run_scene("stick-cup", 50000, dir.path());
  for (const Cage& c : d.cages)
    EXPECT_LE(c.escape_energy, 3.5 * (1 + 1e-12))
        << "ESCAPE ENERGY ABOVE THE TRUE VALUE at (" << c.pose.x << ", " << c.pose.y << ", "
        << c.pose.theta << ")";
  const auto s = nlohmann::json::parse(test::read_file(dir.file("summary.json")));
  const auto& ref = s.at("refinement");
  EXPECT_EQ(ref.at("rounds").get<int>(), 1);
  EXPECT_EQ(ref.at("best_energy").size(), 1u) << "a boundary round analyses nothing";
  EXPECT_GT(ref.at("targets_per_round").at(0).get<int64_t>(),
            ref.at("samples_per_round").at(0).get<int64_t>())
      << "one boundary target per uniform sample, and thin-wall targets besides";
  std::printf("[scene stick-cup] best escape energy %s\n",
              d.cages.empty() ? "none" : std::to_string(d.cages[0].escape_energy).c_str());
  ASSERT_FALSE(d.cages.empty());
  EXPECT_GE(d.cages[0].escape_energy, 0.9 * 3.5);
}

// Issue 31's thin walls: the bar in the cup of plates 0.02 thick (data/scenes/thin-cup-0.02,
// truth 3.5, plates 1/300 of the cup's width). Uniform sampling closes no void at 400,000
// samples; the default's round near thin walls, with the targets that tile the walls' waists
// from the geometry (refined_sampling.h, facing_wall_targets), the certificate's separating
// axes and the certified walls, finds the cage at 0.9 of the truth or more, and stays a
// bound. Seed 2: without the facing targets 0.894 of the truth (measured), with them 0.9999.
TEST(Scenes, ThinCupFindsItsCageNearTheThinWalls) {
  test::TempDir dir;
  const DirectionCages d = run_scene("thin-cup-0.02", 400000, dir.path(), 2);
  ASSERT_FALSE(d.cages.empty()) << "no cage in the 0.02-thick cup at 400,000 samples";
  for (const Cage& c : d.cages)
    EXPECT_LE(c.escape_energy, 3.5 * (1 + 1e-12))
        << "ESCAPE ENERGY ABOVE THE TRUE VALUE at (" << c.pose.x << ", " << c.pose.y << ", "
        << c.pose.theta << ")";
  std::printf("[scene thin-cup-0.02] best escape energy %.6g of 3.5\n", d.cages[0].escape_energy);
  EXPECT_GE(d.cages[0].escape_energy, 0.9 * 3.5);
  const auto s = nlohmann::json::parse(test::read_file(dir.file("summary.json")));
  // About 740 samples in thin walls and 950 cubes along the walls' waists.
  EXPECT_GT(s.at("refinement").at("targets_per_round").at(0).get<int64_t>(), 1200)
      << "the samples in thin walls and the walls' waists";
}

TEST(Scenes, RingSpinningIsACompleteCage) {
  test::TempDir dir;
  const DirectionCages d = run_scene("ring-spinning", 20000, dir.path());
  ASSERT_FALSE(d.cages.empty());
  EXPECT_EQ(d.cages[0].escape_energy, kInf);
  const std::string s = test::read_file(dir.file("summary.json"));
  EXPECT_NE(s.find("\"escape_energy\": \"inf\""), std::string::npos) << s.substr(0, 2000);
}

TEST(Scenes, RingWideHasNoCage) {
  test::TempDir dir;
  const DirectionCages d = run_scene("ring-wide", 20000, dir.path());
  EXPECT_TRUE(d.cages.empty()) << d.cages.size() << " cage(s), best " << d.cages[0].escape_energy;
  const std::string s = test::read_file(dir.file("summary.json"));
  EXPECT_NE(s.find("\"best\": null"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Stage by stage by hand equals the driver; --threads 1 equals --threads 2; huge pages or not.

// obj1 in the parallel jaw through the four stage executables into folder h, as a uniform
// (--refine 0) gravity run of n samples and this seed computes it; `sample_options` go to
// ebcs-sample. The triangulation runs without the huge-page relaunch
// (common/util/huge_pages.h): results must not depend on it.
void stages_by_hand(const std::string& h, int64_t n, int seed,
                    const std::string& sample_options = "") {
  fs::create_directories(h);
  auto r = test::run_command(bin("ebcs-sample") + " -q -p " + obj1() + " -g " + jaw() + " -n " +
                             std::to_string(n) + " --seed " + std::to_string(seed) +
                             sample_options + " -o " + h + "/samples.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command("EBCS_HUGE_PAGES=0 " + bin("ebcs-triangulate") + " -q " + h +
                        "/samples.h5 -o " + h + "/complex.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command(bin("ebcs-filtration") + " -q " + h + "/complex.h5 --direction 90 -o " + h +
                        "/filtration-0.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command(bin("ebcs-persistence") + " -q " + h + "/complex.h5 " + h +
                        "/filtration-0.h5 -o " + h + "/cages-0.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

TEST(Synthesize, StagesByHandEqualTheDriverAndThreadsDoNotMatter) {
  test::TempDir dir;
  const std::string a = dir.file("t1"), b = dir.file("t2"), h = dir.file("hand");
  const int64_t n = 10000;
  // Uniform sampling (--refine 0) is what ebcs-sample does by hand.
  auto r = synthesize(obj1_jaw_args(a, n, 5) + " --refine 0 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = synthesize(obj1_jaw_args(b, n, 5) + " --refine 0 --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_run(a, b, 1);

  ASSERT_NO_FATAL_FAILURE(stages_by_hand(h, n, 5));
  {
    const SampleSet sa = read_samples(a + "/samples.h5"), sh = read_samples(h + "/samples.h5");
    EXPECT_EQ(samples_content_sha256(sa), samples_content_sha256(sh));
    EXPECT_TRUE(sa.x == sh.x && sa.y == sh.y && sa.theta == sh.theta && sa.radius == sh.radius);
  }
  expect_same_complex(read_complex(a + "/complex.h5"), read_complex(h + "/complex.h5"));
  expect_same_filtration(read_filtration(a + "/filtration-0.h5").directions.at(0),
                         read_filtration(h + "/filtration-0.h5").directions.at(0));
  const CagesFile ca = read_cages(a + "/cages-0.h5"), ch = read_cages(h + "/cages-0.h5");
  expect_same_cages_file(ca, ch);
  ASSERT_FALSE(ca.directions.at(0).cages.empty()) << "obj1 in the parallel jaw: no cage at all";
  std::printf("[obj1/jaw n=%lld] %zu cages, best escape energy %.5g\n", (long long)n,
              ca.directions[0].cages.size(), ca.directions[0].cages[0].escape_energy);
}

// With another depth backend the driver's carving still uses the complex's own (the run's
// directions share one checker for it, pipelines/synthesize/steps.h's SceneCheckers): the
// filtration and cages equal the stages by hand, which take the backend from the complex.
TEST(Synthesize, StagesByHandEqualTheDriverWithLibccdDepths) {
  test::TempDir dir;
  const std::string a = dir.file("driver"), h = dir.file("hand");
  const int64_t n = 15000;  // at 6,000 (seed 3) no cage has a finite level to carve
  auto r = synthesize(obj1_jaw_args(a, n, 3) + " --refine 0 --depth-backend libccd");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_NO_FATAL_FAILURE(stages_by_hand(h, n, 3, " --depth-backend libccd"));
  const FiltrationFile fa = read_filtration(a + "/filtration-0.h5"),
                       fh = read_filtration(h + "/filtration-0.h5");
  ASSERT_EQ(fa.carved.size(), 1u);
  EXPECT_GT(fa.carved[0].simplices, 0) << "nothing carved: the test would show nothing";
  expect_same_filtration(fa.directions.at(0), fh.directions.at(0));
  expect_same_cages_file(read_cages(a + "/cages-0.h5"), read_cages(h + "/cages-0.h5"));
}

// Adaptive refinement (the default): --threads 1 equals --threads 2 on every file; the rounds
// are recorded in samples.h5 and summary.json, and a rerun reuses them and reports the same.
TEST(Synthesize, RefinementIsDeterministicAndRecorded) {
  test::TempDir dir;
  const std::string a = dir.file("t1"), b = dir.file("t2"), u = dir.file("uniform");
  const int64_t n = 20000;  // 12,000 uniform: enough for cages to refine
  auto r = synthesize(obj1_jaw_args(a, n, 5) + " --refine 2 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = synthesize(obj1_jaw_args(b, n, 5) + " --refine 2 --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const SampleSet sa = read_samples(a + "/samples.h5"), sb = read_samples(b + "/samples.h5");
  EXPECT_EQ(samples_content_sha256(sa), samples_content_sha256(sb));
  EXPECT_TRUE(sa.x == sb.x && sa.y == sb.y && sa.theta == sb.theta && sa.radius == sb.radius &&
              sa.attempt == sb.attempt && sa.round == sb.round);
  expect_same_run(a, b, 1);

  ASSERT_EQ(sa.size(), size_t(n));
  std::vector<int64_t> per_round(3, 0);
  for (int32_t k : sa.round) {
    ASSERT_TRUE(k >= 0 && k <= 2);
    ++per_round[size_t(k)];
  }
  EXPECT_EQ(per_round[0], std::llround(n * kDefaultRefineFirstFraction));
  EXPECT_GT(per_round[1], 0);
  EXPECT_GT(per_round[2], 0);
  EXPECT_EQ(sa.params.refine_rounds, 2);
  const auto s = nlohmann::json::parse(test::read_file(a + "/summary.json"));
  const auto& ref = s.at("refinement");
  EXPECT_EQ(ref.at("rounds").get<int>(), 2);
  EXPECT_EQ(ref.at("samples_per_round").get<std::vector<int64_t>>(), per_round);
  // Round 1 draws toward the collision boundary (no analysis), round 2 toward the cages found
  // then: a best energy before round 2, then the final.
  EXPECT_EQ(ref.at("best_energy").size(), 2u);
  EXPECT_GE(ref.at("targets_per_round").at(0).get<int64_t>(), per_round[0])
      << "round 1: one boundary target per sample of the uniform pass (and thin-wall ones)";
  EXPECT_GT(ref.at("targets_per_round").at(1).get<int64_t>(), 0) << "no cage target";

  // A rerun reuses everything and reports the same refinement.
  const std::string before = test::read_file(a + "/summary.json");
  r = synthesize(obj1_jaw_args(a, n, 5) + " --refine 2 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a), all_reused(true));
  const auto again = nlohmann::json::parse(test::read_file(a + "/summary.json"));
  EXPECT_EQ(again.at("refinement"), ref);
  // Other rounds are other samples: not reused.
  r = synthesize(obj1_jaw_args(a, n, 5) + " --refine 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(nlohmann::json::parse(test::read_file(a + "/summary.json"))
                   .at("reused")
                   .at("samples")
                   .get<bool>());
  // --refine 0: uniform, no refinement record, every sample of round 0.
  r = synthesize(obj1_jaw_args(u, n, 5) + " --refine 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(nlohmann::json::parse(test::read_file(u + "/summary.json")).contains("refinement"));
  const SampleSet su = read_samples(u + "/samples.h5");
  EXPECT_TRUE(std::all_of(su.round.begin(), su.round.end(), [](int32_t k) { return k == 0; }));
  EXPECT_EQ(su.params.refine_rounds, 0);
}

// The warning of a run with no cage says what happened (issue 31): weak cages pruned by u_t
// (how many, the best, and --min-energy, not "more samples"), or voids that are no cages
// (then more samples). And the default u_t is recorded with its rule.
TEST(Synthesize, NoCageHintSaysWhatHappened) {
  test::TempDir dir;
  SynthesizeOptions o;
  o.part_file = obj1();
  o.gripper_file = jaw();
  o.samples = 10000;
  o.refine = 0;
  o.out_dir = dir.file("pruned");
  o.min_energy = 100;  // above every cage of obj1 in the jaw (the reference is 7.97)
  SynthesizeResult r = run_synthesis(o);
  ASSERT_FALSE(r.warnings.empty());
  const std::string w = r.warnings.back();
  EXPECT_NE(w.find("weaker cage(s) were pruned"), std::string::npos) << w;
  EXPECT_NE(w.find("--min-energy 4."), std::string::npos) << w;  // the best pruned, ~4.4
  EXPECT_EQ(w.find("more samples"), std::string::npos) << w;
  EXPECT_NE(w.find("u_t = 100 (--min-energy)"), std::string::npos) << w;
  double best = -kInf;
  int64_t pruned = 0;
  for (const DirectionCages& d : r.cages.directions) {
    best = std::max(best, d.best_pruned_energy);
    pruned += d.pruned_cages;
  }
  EXPECT_GT(pruned, 0);
  EXPECT_GT(best, 4.0);
  // Giving the printed value keeps that cage.
  const size_t at = w.find("--min-energy ") + 13;
  o.min_energy = std::stod(w.substr(at));
  o.out_dir = dir.file("kept");
  r = run_synthesis(o);
  ASSERT_FALSE(r.cages.directions.at(0).cages.empty()) << "--min-energy " << o.min_energy;

  o.samples = 3000;  // too few for any cage of obj1: voids, but no cage
  o.min_energy = kDefaultMinEnergy;
  o.out_dir = dir.file("few");
  r = run_synthesis(o);
  ASSERT_FALSE(r.warnings.empty());
  const std::string few = r.warnings.back();
  EXPECT_NE(few.find("more samples (--samples, now 3000)"), std::string::npos) << few;
  EXPECT_EQ(few.find("weaker cage"), std::string::npos) << few;
  EXPECT_NE(few.find("(the default, 0.04 * rho * force_bound)"), std::string::npos) << few;
  const auto s = nlohmann::json::parse(test::read_file(dir.file("few") + "/summary.json"));
  EXPECT_NEAR(s.at("parameters").at("u_t").get<double>(), 0.04 * s.at("parameters").at("rho").get<double>(),
              1e-9);
  EXPECT_EQ(s.at("parameters").at("relative_defaults").at("u_t"), "0.04 * rho * force_bound");
}

// The best escape energy a run folder's summary.json lists (0: none).
double best_energy_in(const std::string& out) {
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  return s.at("best").is_null() ? 0.0 : s.at("best").at("escape_energy").get<double>();
}

// Issue 31's case: obj1 in the jaw at 12,500 samples, where the three cage rounds of earlier
// versions ended at 0.55 of the reference (4.4 against 7.97), seeds 1 and 2, while a uniform
// run of the same count reached 0.99: their first pass closed only a minor cage and every
// round went to its passages. The default (one boundary round) must reach 0.9 of the
// reference and not fall below the uniform run by more than noise (0.02 of the reference).
TEST(Synthesize, DefaultRefinementDoesNotLoseTheBestCageOfObj1) {
  const double reference = 7.97;  // data/reference-energies.csv
  test::TempDir dir;
  for (int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::string d = dir.file("default" + std::to_string(seed)),
                      u = dir.file("uniform" + std::to_string(seed));
    auto r = synthesize(obj1_jaw_args(d, 12500, seed) + " --threads 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = synthesize(obj1_jaw_args(u, 12500, seed) + " --refine 0 --threads 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const double bd = best_energy_in(d), bu = best_energy_in(u);
    std::printf("[obj1 jaw 12500 seed %d] default %.4f, uniform %.4f of the reference\n", seed,
                bd / reference, bu / reference);
    EXPECT_GE(bd, 0.9 * reference);
    EXPECT_GE(bd, bu - 0.02 * reference);
  }
}

// The worst seed of another row: obj2 in the Barrett hand at 50,000 samples, seed 5, where the
// first round's rest all toward the collision boundary ended at 0.928 of the reference while a
// uniform run reached 0.976 (its last 10,000 uniform samples close the best cage's passage,
// the boundary's do not). From 40,000 samples half of the rest is uniform (refine.h,
// kHalfBoundaryFrom): measured 0.980. The default must not fall below the uniform run by more
// than noise.
TEST(Synthesize, DefaultRefinementDoesNotLoseTheBestCageOfObj2InTheBarrettHand) {
  const double reference = 7.64;  // data/reference-energies.csv
  test::TempDir dir;
  const std::string args = "-p " + test::data_path("parts/obj2.wkt") + " -g " +
                           test::data_path("grippers/barrett_fig5.wkt") +
                           " -n 50000 --seed 5 --threads 2 -o ";
  auto r = synthesize(args + dir.file("default"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = synthesize(args + dir.file("uniform") + " --refine 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double bd = best_energy_in(dir.file("default"));
  const double bu = best_energy_in(dir.file("uniform"));
  std::printf("[obj2 barrett 50000 seed 5] default %.4f, uniform %.4f of the reference\n",
              bd / reference, bu / reference);
  EXPECT_GE(bd, bu - 0.02 * reference);
}

// Issue 31's worst row at 12,500 samples: obj3 in the jaw, seed 2. The best cage's void holds
// two pockets of the free space, at 359 degrees (its floor at y 5.67) and at 8 degrees (5.42),
// joined by a narrow passage well below the escape level; the certified descent only goes
// down and stayed in the first (4.149, the second cage; the best was another at 0.871 of the
// reference). The basin search (lowest_reachable, common/verify/descent.h) crosses the passage:
// 4.40, 0.909 of the reference. Without it (CageOptions::basin_search) this fails.
TEST(Synthesize, BasinSearchFindsTheLowerPocketOfObj3) {
  const double reference = 4.84;  // data/reference-energies.csv
  test::TempDir dir;
  auto r = synthesize("-p " + test::data_path("parts/obj3.wkt") + " -g " + jaw() +
                      " -n 12500 --seed 2 --threads 2 --min-energy 0 -o " + dir.file("o"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = nlohmann::json::parse(test::read_file(dir.file("o") + "/summary.json"));
  const auto& best = s.at("best");
  ASSERT_FALSE(best.is_null());
  std::printf("[obj3 jaw 12500 seed 2] %.4f of the reference at theta %.1f\n",
              best.at("escape_energy").get<double>() / reference,
              best.at("theta_deg").get<double>());
  EXPECT_GE(best.at("escape_energy").get<double>(), 0.9 * reference);
  // The pocket at 8 degrees (theta within 30 degrees of 0), not the cage at 254.
  const double theta = best.at("theta_deg").get<double>();
  EXPECT_LT(std::min(theta, 360 - theta), 30.0) << theta;
}

// Escape carving (--carve-cages): recorded in the filtration file and summary.json; another
// count redoes the filtration (not the samples: refinement rounds target the uncarved
// passages), the same count reuses everything; 0 turns it off and never gives a higher energy.
// --refine not given: the rounds follow the sample count (default_refine_rounds), are
// recorded as given explicitly would be, and an explicit --refine is taken as given.
TEST(Synthesize, DefaultRefinementRoundsFollowTheSampleCount) {
  EXPECT_EQ(default_refine_rounds(1), 1);
  EXPECT_EQ(default_refine_rounds(149999), 1);
  EXPECT_EQ(default_refine_rounds(2000000), 1);
  // The round is half near thin walls (if any), the rest toward the boundary under 40,000,
  // half of it under 150,000 and uniform from there.
  EXPECT_EQ(default_refine_options(39999).boundary_share_of_first, 1.0);
  EXPECT_EQ(default_refine_options(40000).boundary_share_of_first, 0.5);
  EXPECT_EQ(default_refine_options(149999).thin_share, 0.5);
  EXPECT_EQ(default_refine_options(149999).boundary_share_of_first, 0.5);
  EXPECT_EQ(default_refine_options(150000).thin_share, 0.5);
  EXPECT_EQ(default_refine_options(150000).boundary_share_of_first, 0.0);
  EXPECT_EQ(default_refine_first_fraction(24999), 0.6);
  EXPECT_EQ(default_refine_first_fraction(25000), 0.8);
  SynthesizeOptions o;
  EXPECT_EQ(o.refine, kAutoRefineRounds);
  EXPECT_EQ(o.refine_first_fraction, kAutoRefineFirstFraction);
  o.samples = 100000;
  EXPECT_EQ(resolved_options(o).refine, 1);
  EXPECT_EQ(resolved_options(o).refine_first_fraction, 0.8);
  for (const int given : {0, 1, 5}) {
    o.refine = given;
    EXPECT_EQ(resolved_options(o).refine, given);
  }
  o.part_file = o.gripper_file = o.out_dir = "x";
  o.refine = -2;
  EXPECT_THROW(validate_options(o), UsageError);

  test::TempDir dir;
  const std::string a = dir.file("auto");
  auto r = synthesize(obj1_jaw_args(a, 6000, 5));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = nlohmann::json::parse(test::read_file(a + "/summary.json"));
  EXPECT_EQ(s.at("parameters").at("refine").get<int>(), 1);
  EXPECT_EQ(s.at("refinement").at("rounds").get<int>(), 1);
  EXPECT_EQ(s.at("refinement").at("first_fraction").get<double>(), 0.6);
  EXPECT_EQ(s.at("refinement").at("samples_per_round").size(), 2u);
  EXPECT_EQ(read_samples(a + "/samples.h5").params.refine_rounds, 1);
  // The same run asked for explicitly: everything is reused.
  r = synthesize(obj1_jaw_args(a, 6000, 5) + " --refine 1 --refine-first-fraction 0.6");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a), all_reused(true));
  // An explicit other count is other samples.
  r = synthesize(obj1_jaw_args(a, 6000, 5) + " --refine 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto one = nlohmann::json::parse(test::read_file(a + "/summary.json"));
  EXPECT_EQ(one.at("parameters").at("refine").get<int>(), 2);
  EXPECT_FALSE(one.at("reused").at("samples").get<bool>());
}

TEST(Synthesize, CarvingIsRecordedAndDecidesReuse) {
  test::TempDir dir;
  const std::string a = dir.file("carved"), z = dir.file("plain");
  const int64_t n = 20000;
  auto r = synthesize(obj1_jaw_args(a, n, 5));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const FiltrationFile fa = read_filtration_header(a + "/filtration-0.h5");
  EXPECT_EQ(fa.carve_cages, kDefaultCarveCages);
  ASSERT_EQ(fa.carved.size(), 1u);
  EXPECT_GT(fa.carved[0].simplices, 0);
  const auto sj = nlohmann::json::parse(test::read_file(a + "/summary.json"));
  EXPECT_EQ(sj.at("parameters").at("carve_cages").get<int>(), kDefaultCarveCages);
  EXPECT_GT(sj.at("timings_s").at("filtration").get<double>(), 0);

  r = synthesize(obj1_jaw_args(a, n, 5) + " --carve-cages 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a), all_reused(true));
  r = synthesize(obj1_jaw_args(a, n, 5) + " --carve-cages 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto one = nlohmann::json::parse(test::read_file(a + "/summary.json")).at("reused");
  EXPECT_TRUE(one.at("samples").get<bool>());
  EXPECT_TRUE(one.at("complex").get<bool>());
  EXPECT_FALSE(one.at("filtration").get<bool>());
  EXPECT_FALSE(one.at("persistence").get<bool>());
  EXPECT_EQ(read_filtration_header(a + "/filtration-0.h5").carve_cages, 1);

  r = synthesize(obj1_jaw_args(z, n, 5) + " --carve-cages 0 --refine 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const FiltrationFile fz = read_filtration_header(z + "/filtration-0.h5");
  EXPECT_EQ(fz.carve_cages, 0);
  EXPECT_TRUE(fz.carved.empty());
  // Carving only raises values: on the same uniform samples the carved best is never lower.
  const std::string zc = dir.file("plain-carved");
  r = synthesize(obj1_jaw_args(zc, n, 5) + " --refine 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto best = [&](const std::string& d) {
    return nlohmann::json::parse(test::read_file(d + "/summary.json"))
        .at("best")
        .at("escape_energy")
        .get<double>();
  };
  EXPECT_GE(best(zc), best(z));
  EXPECT_EQ(samples_content_sha256(read_samples(z + "/samples.h5")),
            samples_content_sha256(read_samples(zc + "/samples.h5")));

  // Out of range: refused before any work, nothing written.
  const std::string bad = dir.file("bad");
  r = synthesize(obj1_jaw_args(bad, n, 5) + " --carve-cages -1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--carve-cages"), std::string::npos) << r.output;
  EXPECT_FALSE(test::file_exists(bad));
}

// ---------------------------------------------------------------------------------------
// Reuse.

TEST(Synthesize, ReuseForceAndChangedParameters) {
  test::TempDir dir;
  const std::string a = dir.file("run");
  const int64_t n = 5000;
  auto r = synthesize(obj1_jaw_args(a, n));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a), all_reused(false));
  const std::vector<CagesFile> first = read_run_cages(a, 1);
  const std::string csv = test::read_file(a + "/cages.csv");
  const auto mtime = fs::last_write_time(a + "/complex.h5");
  const std::vector<double> first_x = read_samples(a + "/samples.h5").x;

  // Again: every stage reused, same cages, files untouched.
  r = synthesize(obj1_jaw_args(a, n));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a), all_reused(true));
  expect_same_cages_file(read_run_cages(a, 1)[0], first[0]);
  EXPECT_EQ(test::read_file(a + "/cages.csv"), csv);
  EXPECT_EQ(fs::last_write_time(a + "/complex.h5"), mtime);

  // --force redoes everything, with identical results.
  r = synthesize(obj1_jaw_args(a, n) + " --force");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a), all_reused(false));
  expect_same_cages_file(read_run_cages(a, 1)[0], first[0]);

  // Another seed: new samples, so nothing downstream can be reused.
  r = synthesize(obj1_jaw_args(a, n, 2));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a), all_reused(false));
  EXPECT_NE(read_samples(a + "/samples.h5").x, first_x);
  const CagesFile seed2 = read_run_cages(a, 1)[0];
  EXPECT_NE(seed2.filtration_content_sha256, first[0].filtration_content_sha256);

  // Only the persistence parameter changes: samples, complex and filtration reused.
  r = synthesize(obj1_jaw_args(a, n, 2) + " --min-energy 0.25");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a),
            "{\"complex\": true, \"filtration\": true, \"persistence\": false, \"samples\": true}");
  // A different direction: filtration and persistence redone.
  r = synthesize(obj1_jaw_args(a, n, 2) + " --min-energy 0.25 --direction 80");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(
      reused_of(a),
      "{\"complex\": true, \"filtration\": false, \"persistence\": false, \"samples\": true}");
  EXPECT_EQ(read_cages(a + "/cages-0.h5").directions.at(0).angle_deg, 80);
  // Back to seed 1: equal to the first run again.
  r = synthesize(obj1_jaw_args(a, n));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a), all_reused(false));
  expect_same_cages_file(read_run_cages(a, 1)[0], first[0]);
}

// --no-filtration-files keeps only the cages: the same cages and the same summary (which
// still names each filtration file and its content hash), no filtration file, an earlier
// one of another run removed, and a rerun reuses everything without one.
TEST(Synthesize, NoFiltrationFilesKeepsTheSameResults) {
  test::TempDir dir;
  const std::string a = dir.file("with"), b = dir.file("without");
  const std::string push = " --mode push --directions 2 --angle-limit 20 --center 90 --refine 0";
  const int64_t n = 4000;
  auto r = synthesize(obj1_jaw_args(a, n) + push);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // An earlier run of another seed leaves filtration files that do not fit the next one.
  r = synthesize(obj1_jaw_args(b, n, 2) + push);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(b + "/filtration-1.h5"));
  r = synthesize(obj1_jaw_args(b, n) + push + " --no-filtration-files");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(b), all_reused(false));
  EXPECT_FALSE(fs::exists(b + "/filtration-0.h5"));
  EXPECT_FALSE(fs::exists(b + "/filtration-1.h5"));
  for (size_t k = 0; k < 2; ++k)
    expect_same_cages_file(read_run_cages(a, 2)[k], read_run_cages(b, 2)[k]);
  EXPECT_EQ(test::read_file(a + "/cages.csv"), test::read_file(b + "/cages.csv"));
  auto summary = [](const std::string& d) {
    auto s = nlohmann::json::parse(test::read_file(d + "/summary.json"));
    s.erase("timings_s");
    s.erase("reused");
    s["parameters"].erase("out");
    return s;
  };
  EXPECT_EQ(summary(a), summary(b));
  EXPECT_TRUE(summary(b).at("stage_files").contains("filtration-1.h5"));
  // Without the flag a rerun reuses the cages and needs no filtration file.
  r = synthesize(obj1_jaw_args(b, n) + push);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(b), all_reused(true));
  EXPECT_FALSE(fs::exists(b + "/filtration-0.h5"));
  // Pictures of the voids need the filtration files.
  r = synthesize(obj1_jaw_args(b, n) + push + " --no-filtration-files --render");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--no-filtration-files cannot go with --render"), std::string::npos)
      << r.output;
}

// Starts `command` (no shell redirections needed: output goes to `log`), waits `delay`,
// SIGKILLs it; returns true if it was killed (false if it had already finished).
bool kill_after(const std::string& command, const std::string& log,
                std::chrono::milliseconds delay) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = "exec " + command + " >" + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), (char*)nullptr);
    _exit(127);
  }
  std::this_thread::sleep_for(delay);
  int status = 0;
  if (waitpid(pid, &status, WNOHANG) == pid) return false;
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

TEST(Synthesize, KilledRunsResumeToIdenticalResults) {
  test::TempDir dir;
  const std::string ref = dir.file("ref");
  const int64_t n = 6000;
  // Push mode: several directions, so a kill can land between their files too.
  const std::string extra = " --mode push --directions 3";
  // The kill points are fractions of the faster of two uninterrupted runs: timed once, under
  // the load of the tests beside it, the run could come out slow enough that the killed runs
  // finished before their kill (under 3 of 5 killed, in one suite run of 366 on 2 cores).
  double full = 0;
  test::CommandResult r;
  for (const std::string& out : {ref, dir.file("ref2")}) {
    const auto t0 = std::chrono::steady_clock::now();
    r = synthesize(obj1_jaw_args(out, n) + extra);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    full = full == 0 ? t : std::min(full, t);
  }
  // Kill points spread over the run (sampling, triangulation, writing, per-direction stages),
  // and repeated kills into the same folder before the final rerun.
  const std::vector<double> fractions = {0.05, 0.3, 0.6, 0.85};
  int killed = 0;
  for (size_t i = 0; i < fractions.size(); ++i) {
    const std::string out = dir.file("k" + std::to_string(i));
    const auto ms = std::chrono::milliseconds(int64_t(1000 * full * fractions[i]));
    killed += kill_after(bin("ebcs-synthesize") + " -q " + obj1_jaw_args(out, n) + extra,
                         dir.file("log"), ms);
    // Twice, a second kill into the same folder, later in the (partly reused) run.
    if (i == 1)
      killed += kill_after(bin("ebcs-synthesize") + " -q " + obj1_jaw_args(out, n) + extra,
                           dir.file("log"), ms * 2);
    r = synthesize(obj1_jaw_args(out, n) + extra);
    ASSERT_EQ(r.exit_code, 0) << "rerun after kill at " << fractions[i] << ": " << r.output;
    SCOPED_TRACE(testing::Message() << "killed at " << fractions[i] << " of " << full << " s");
    expect_same_run(ref, out, 3);
  }
  std::printf("[kill] uninterrupted run %.2f s; %d of %zu runs were killed before finishing\n",
              full, killed, fractions.size() + 1);
  EXPECT_GE(killed, 3);
}

// ---------------------------------------------------------------------------------------
// Push mode.

// summary.json's directions in rank order: their angles.
std::vector<double> ranked_angles(const std::string& dir) {
  const auto s = nlohmann::json::parse(test::read_file(dir + "/summary.json"));
  std::vector<double> out;  // "directions" is in rank order
  for (const auto& d : s.at("directions")) out.push_back(d.at("angle_deg").get<double>());
  return out;
}

TEST(Synthesize, PushModeFiveDirections) {
  test::TempDir dir;
  const std::string a = dir.file("t1"), b = dir.file("t2");
  // 12,000: at 8,000 the default boundary round leaves four of the five directions without a
  // cage (the three cage rounds of earlier versions had all five; 12,000 has all five again).
  const int64_t n = 12000;
  // M = 5 directions over 90 +- 10 degrees (at this sample count the paper's +-45 leaves
  // cages in the middle direction only), cages down to 0.2.
  const std::string push = " --mode push --directions 5 --angle-limit 10 --min-energy 0.2";
  auto r = synthesize(obj1_jaw_args(a, n) + push + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = synthesize(obj1_jaw_args(b, n) + push + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_run(a, b, 5);
  const std::vector<double> angles = {80, 85, 90, 95, 100};

  // Per direction, by hand on the same complex: ebcs-filtration --direction A and
  // ebcs-persistence --mode push.
  std::vector<DirectionCages> per;
  for (size_t k = 0; k < angles.size(); ++k) {
    SCOPED_TRACE(testing::Message() << "direction " << angles[k]);
    char arg[32];
    std::snprintf(arg, sizeof arg, "%.17g", angles[k]);
    const std::string f = dir.file("f" + std::to_string(k) + ".h5"),
                      c = dir.file("c" + std::to_string(k) + ".h5");
    r = test::run_command(bin("ebcs-filtration") + " -q " + a + "/complex.h5 --direction " + arg +
                          " -o " + f);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = test::run_command(bin("ebcs-persistence") + " -q --mode push --min-energy 0.2 " + a +
                          "/complex.h5 " + f + " -o " + c);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_same_filtration(
        read_filtration(f).directions.at(0),
        read_filtration(a + "/filtration-" + std::to_string(k) + ".h5").directions.at(0));
    const CagesFile hand = read_cages(c),
                    run = read_cages(a + "/cages-" + std::to_string(k) + ".h5");
    expect_same_cages_file(hand, run);
    ASSERT_EQ(run.directions.size(), 1u);
    EXPECT_EQ(run.directions[0].angle_deg, angles[k]);
    EXPECT_EQ(run.parameters.at("mode"), "push");
    per.push_back(run.directions[0]);
  }
  // Cages within a direction: reachable first, then escape energy decreasing; none below u_t.
  int reachable = 0, unreachable = 0;
  for (const DirectionCages& d : per)
    for (size_t i = 0; i < d.cages.size(); ++i) {
      EXPECT_GE(d.cages[i].escape_energy, 0.2);
      (d.cages[i].reachable ? reachable : unreachable)++;
      if (i == 0) continue;
      const Cage &p = d.cages[i - 1], &c = d.cages[i];
      EXPECT_TRUE(p.reachable > c.reachable ||
                  (p.reachable == c.reachable && p.escape_energy >= c.escape_energy))
          << "cages out of order in direction " << d.angle_deg;
    }
  // Directions ranked by their best cage (reachable first, then energy).
  const std::vector<double> ranked = ranked_angles(a);
  ASSERT_EQ(ranked.size(), 5u);
  auto best_of = [&](double angle) -> const Cage* {
    for (const DirectionCages& d : per)
      if (d.angle_deg == angle) return d.cages.empty() ? nullptr : &d.cages[0];
    ADD_FAILURE() << "no direction " << angle;
    return nullptr;
  };
  std::printf("[push obj1/jaw n=%lld] ranking:", (long long)n);
  for (size_t i = 0; i < ranked.size(); ++i) {
    const Cage* c = best_of(ranked[i]);
    std::printf(
        " %g (%s)", ranked[i],
        c ? (std::to_string(c->escape_energy) + (c->reachable ? "" : " unreachable")).c_str()
          : "none");
    if (i == 0) continue;
    const Cage *p = best_of(ranked[i - 1]), *q = c;
    if (!q) continue;
    ASSERT_TRUE(p) << "a direction without cages ranked above one with";
    EXPECT_TRUE(p->reachable > q->reachable ||
                (p->reachable == q->reachable && p->escape_energy >= q->escape_energy))
        << "directions out of order at rank " << i + 1;
  }
  std::printf("; %d reachable and %d unreachable cages\n", reachable, unreachable);
  for (const DirectionCages& d : per) EXPECT_FALSE(d.cages.empty()) << "no cage at " << d.angle_deg;
}

// ---------------------------------------------------------------------------------------
// Complete cages of obj1 in the four-finger disc gripper (Fig. 5, row 2). Measured best
// escape energy by sample count (seeds 1-5/6): 5k no cage; 10k finite (1.6-3.3); 15k finite
// (3.0-5.7); 20k inf for 4 of 6 seeds; 25k inf for 6 of 6; 30k inf for seeds 1-3.

TEST(Synthesize, FourFingerDiscGivesACompleteCage) {
  test::TempDir dir;
  SynthesizeOptions o;
  o.part_file = obj1();
  o.gripper_file = gripper("four_finger_disc_fig5_row2");
  o.samples = 30000;
  int complete_seeds = 0;
  const std::vector<uint64_t> seeds = {1, 3};
  for (uint64_t seed : seeds) {
    o.seed = seed;
    o.out_dir = dir.file("s" + std::to_string(seed));
    const SynthesizeResult r = run_synthesis(o);
    const DirectionCages& d = r.cages.directions.at(0);
    const bool complete = !d.cages.empty() && std::isinf(d.cages[0].escape_energy);
    complete_seeds += complete;
    std::printf("[four-finger obj1 n=%lld seed %llu] %zu cages, best %g\n", (long long)o.samples,
                (unsigned long long)seed, d.cages.size(),
                d.cages.empty() ? 0.0 : d.cages[0].escape_energy);
  }
  EXPECT_EQ(complete_seeds, int(seeds.size()));
}

// ---------------------------------------------------------------------------------------
// PHAT and union-find give the same pairs on a real run.

TEST(Synthesize, PhatAndUnionFindAgree) {
  test::TempDir dir;
  const std::string a = dir.file("run");
  auto r = synthesize(obj1_jaw_args(a, 8000) + " --mode push --directions 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<CagesFile> uf = read_run_cages(a, 2);
  // The PHAT engine computes both and throws if the pairs differ; the persistence stage is
  // redone (engine is one of its parameters), the others reused.
  r = synthesize(obj1_jaw_args(a, 8000) + " --mode push --directions 2 --engine phat");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(reused_of(a),
            "{\"complex\": true, \"filtration\": true, \"persistence\": false, \"samples\": true}");
  const std::vector<CagesFile> ph = read_run_cages(a, 2);
  size_t pairs = 0;
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(ph[k].parameters.at("engine"), "phat");
    expect_same_direction(uf[k].directions.at(0), ph[k].directions.at(0));
    pairs += uf[k].directions[0].pairs.size();
    EXPECT_GT(ph[k].timings.count("persistence_phat"), 0u);
  }
  EXPECT_GT(pairs, 10u);
  // The stage by hand with --engine phat on one filtration file.
  r = test::run_command(bin("ebcs-persistence") + " -q --mode push --engine phat " + a +
                        "/complex.h5 " + a + "/filtration-1.h5 -o " + dir.file("c.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_direction(read_cages(dir.file("c.h5")).directions.at(0), uf[1].directions.at(0));
}

// ---------------------------------------------------------------------------------------
// Bad inputs: exit code 3 and a message naming the file.

void expect_bad_input(const std::string& command, const std::string& file) {
  const auto r = test::run_command(command);
  EXPECT_EQ(r.exit_code, 3) << command << "\n" << r.output;
  EXPECT_NE(r.output.find(file), std::string::npos)
      << "message does not name " << file << ": " << r.output;
}

void write_stub(const std::string& path, const std::string& format, int64_t version) {
  h5::File f = h5::File::create(path);
  f.set_format(format, version);
  f.mark_complete();
  f.close();
}

void copy_truncated(const std::string& from, const std::string& to, double fraction) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  fs::resize_file(to, uintmax_t(fs::file_size(to) * fraction));
}

TEST(Synthesize, BadInputsExit3NamingTheFile) {
  test::TempDir dir;
  const std::string a = dir.file("run");
  auto r = synthesize(obj1_jaw_args(a, 3000));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string samples = a + "/samples.h5", complex = a + "/complex.h5",
                    filt = a + "/filtration-0.h5";
  const std::string tri = bin("ebcs-triangulate") + " -q ", fil = bin("ebcs-filtration") + " -q ",
                    per = bin("ebcs-persistence") + " -q ";
  const std::string out = " -o " + dir.file("out.h5");

  // Foreign files.
  expect_bad_input(tri + complex + out, complex);
  expect_bad_input(fil + samples + out, samples);
  expect_bad_input(per + samples + " " + filt + out, samples);
  expect_bad_input(per + complex + " " + complex + out, complex);
  expect_bad_input(per + complex + " " + samples + out, samples);
  // Older and newer layouts.
  const std::string old_s = dir.file("old-samples.h5"), old_c = dir.file("old-complex.h5"),
                    old_f = dir.file("old-filtration.h5"), new_c = dir.file("new-complex.h5");
  write_stub(old_s, kSamplesFormat, kSamplesFormatVersion - 1);
  write_stub(old_c, kComplexFormat, kComplexFormatVersion - 1);
  write_stub(old_f, kFiltrationFormat, kFiltrationFormatVersion - 1);
  write_stub(new_c, kComplexFormat, kComplexFormatVersion + 1);
  expect_bad_input(tri + old_s + out, old_s);
  expect_bad_input(fil + old_c + out, old_c);
  expect_bad_input(fil + new_c + out, new_c);
  expect_bad_input(per + old_c + " " + filt + out, old_c);
  expect_bad_input(per + complex + " " + old_f + out, old_f);
  // A file of the right kind whose content is missing (a stub with only the root attributes).
  const std::string empty_c = dir.file("empty-complex.h5");
  write_stub(empty_c, kComplexFormat, kComplexFormatVersion);
  expect_bad_input(fil + empty_c + out, empty_c);
  // Truncated files at several lengths.
  for (double frac : {0.1, 0.5, 0.9, 0.999}) {
    SCOPED_TRACE(frac);
    const std::string ts = dir.file("cut-samples.h5"), tc = dir.file("cut-complex.h5"),
                      tf = dir.file("cut-filtration.h5");
    copy_truncated(samples, ts, frac);
    copy_truncated(complex, tc, frac);
    copy_truncated(filt, tf, frac);
    expect_bad_input(tri + ts + out, ts);
    expect_bad_input(fil + tc + out, tc);
    expect_bad_input(per + tc + " " + filt + out, tc);
    expect_bad_input(per + complex + " " + tf + out, tf);
  }
  // A text file and a missing file.
  const std::string txt = dir.file("notes.h5");
  test::write_file(txt, "not hdf5\n");
  expect_bad_input(fil + txt + out, txt);
  expect_bad_input(per + complex + " " + dir.file("missing.h5") + out, dir.file("missing.h5"));
  // A filtration of another complex (same kind, valid, but the wrong input).
  const std::string b = dir.file("other");
  r = synthesize(obj1_jaw_args(b, 3000, 9));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_bad_input(per + complex + " " + b + "/filtration-0.h5" + out, b + "/filtration-0.h5");
  // Nothing was written for any refused input.
  EXPECT_FALSE(test::file_exists(dir.file("out.h5")));
}

}  // namespace
}  // namespace ebcs

namespace ebcs {
namespace {

// ebcs-synthesize --cells: several direction sets from one complex, each cell's files those of
// a run of its options (timings and reuse flags aside), and the refusals.
TEST(Synthesize, CellsEqualRunsOfTheirOptions) {
  test::TempDir dir;
  const int64_t n = 4000;
  const std::vector<std::pair<std::string, std::string>> sets = {
      {"down", "--mode gravity --direction 90"},
      {"push3", "--mode push --directions 3 --angle-limit 30 --center 90"},
      {"three", "--mode push --angles 60,90,120"},
      {"side", "--mode gravity --direction 60"}};
  nlohmann::json cells = nlohmann::json::object();
  cells["cells"] = nlohmann::json::array();
  for (const auto& [name, flags] : sets) {
    nlohmann::json args = nlohmann::json::array();
    std::istringstream words(flags);
    for (std::string w; words >> w;) args.push_back(w);
    cells["cells"].push_back({{"out", dir.file("cells/" + name)}, {"args", args}});
  }
  const std::string file = dir.file("cells.json");
  test::write_file(file, cells.dump());
  auto r = synthesize(obj1_jaw_args(dir.file("work"), n) + " --refine 0 --threads 2 --cells " + file);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto summary = [](const std::string& d) {
    auto s = nlohmann::json::parse(test::read_file(d + "/summary.json"));
    s.erase("timings_s");
    s.erase("reused");
    return s;
  };
  for (const auto& [name, flags] : sets) {
    SCOPED_TRACE(name);
    const std::string single = dir.file("single/" + name);
    r = synthesize(obj1_jaw_args(single, n) + " --refine 0 --threads 1 " + flags);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(test::read_file(dir.file("cells/" + name) + "/cages.csv"),
              test::read_file(single + "/cages.csv"));
    EXPECT_EQ(summary(dir.file("cells/" + name)), summary(single));
  }
  // One filtration per distinct direction (90, 60, 120), the persistence per mode asked.
  const auto manifest = nlohmann::json::parse(test::read_file(dir.file("work/cells.json")));
  ASSERT_EQ(manifest["directions"].size(), 3u);
  EXPECT_EQ(manifest["directions"][0]["cages"].size(), 2u);  // 90: gravity and push
  EXPECT_EQ(manifest["directions"][1]["cages"].size(), 2u);  // 60: push and gravity
  EXPECT_EQ(manifest["directions"][2]["cages"].size(), 1u);  // 120: push
  for (const auto& d : manifest["directions"]) {
    EXPECT_TRUE(fs::exists(dir.file("work/") + d["filtration"].get<std::string>()));
    for (const auto& [mode, f] : d["cages"].items())
      EXPECT_TRUE(fs::exists(dir.file("work/") + f.get<std::string>())) << mode;
  }
  ASSERT_EQ(manifest["cells"].size(), sets.size());
  EXPECT_EQ(manifest["cells"][1]["files"]["cages-2.h5"], "cages-push-d2.h5");

  // Refusals: refined sampling, directions on the command line, two cells in one folder, a
  // cell's bad option (usage, 2), a file that is not a cells file (bad input, 3).
  const std::string base = obj1_jaw_args(dir.file("work2"), n) + " --cells " + file;
  r = synthesize(base + " --refine 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--cells needs uniform sampling"), std::string::npos) << r.output;
  r = synthesize(base + " --refine 0 --mode push");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const std::string twice = dir.file("twice.json"), bad = dir.file("bad.json"),
                    junk = dir.file("junk.json");
  test::write_file(twice, "{\"cells\": [{\"out\": \"" + dir.file("x") + "\"}, {\"out\": \"" +
                              dir.file("x") + "\"}]}");
  test::write_file(bad, "{\"cells\": [{\"out\": \"" + dir.file("y") +
                            "\", \"args\": [\"--mode\", \"gravity\", \"--angles\", \"60\"]}]}");
  test::write_file(junk, "[1, 2");
  r = synthesize(obj1_jaw_args(dir.file("work2"), n) + " --refine 0 --cells " + twice);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("two cells write into"), std::string::npos) << r.output;
  r = synthesize(obj1_jaw_args(dir.file("work2"), n) + " --refine 0 --cells " + bad);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cell 1"), std::string::npos) << r.output;
  r = synthesize(obj1_jaw_args(dir.file("work2"), n) + " --refine 0 --cells " + junk);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(junk), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.file("work2")));
  EXPECT_FALSE(fs::exists(dir.file("x")));
}

}  // namespace
}  // namespace ebcs
