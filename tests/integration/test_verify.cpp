// ebcs-verify end to end: upper bounds on the analytic scenes within 2% of the truth, the
// complete cage left without an escape path, an inflated lower bound caught (exit 4), and
// u- <= u+ on every reported cage of obj1..obj7 in the paper's three grippers.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/io/cages_file.h"
#include "common/io/verify_file.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string synthesize(const std::string& part, const std::string& gripper, const std::string& out,
                       int samples) {
  const auto r = test::run_command(test::bin_path("ebcs-synthesize") + " --part " + part +
                                   " --gripper " + gripper + " --samples " +
                                   std::to_string(samples) + " --quiet --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

test::CommandResult verify(const std::string& dir, const std::string& extra) {
  return test::run_command(test::bin_path("ebcs-verify") + " " + dir + " --quiet " + extra);
}

double number(const Json& j) {
  return j.is_string() ? (j == "inf" ? INFINITY : NAN) : j.get<double>();
}

// The 32-gon rests flat (centre cos(pi/32) above its support) on the floor and on the wall it
// escapes over: the true escape level of every pose of the cup is the wall's height plus that.
TEST(Verify, AnalyticScenesUpperBoundWithinTwoPercent) {
  test::TempDir tmp;
  const double inradius = std::cos(M_PI / 32);
  for (auto [scene, wall] : {std::pair<const char*, double>{"cup", 1.0}, {"cup-low-wall", 0.0}}) {
    const std::string s = test::data_path(std::string("scenes/") + scene);
    const std::string dir = synthesize(s + "/part.wkt", s + "/gripper.wkt", tmp.file(scene), 25000);
    const auto r = verify(dir, "--time-limit 10");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Json j = Json::parse(test::read_file(dir + "/verify.json"));
    int cages = 0;
    for (const Json& d : j["directions"])
      for (const Json& c : d["cages"]) {
        ++cages;
        const double lower = number(c["escape_energy"]), upper = number(c["escape_energy_upper"]);
        const double truth = wall + inradius - c["potential"].get<double>();
        EXPECT_LE(lower, upper) << scene;
        EXPECT_GE(upper, truth - 1e-9) << scene << ": an escape path below the true level";
        EXPECT_LE(upper, 1.02 * truth) << scene;
        std::printf("%s cage %d: u- %.4f u+ %.4f truth %.4f (u+/truth %.4f) in %.2f s\n", scene,
                    c["cage_rank"].get<int>(), lower, upper, truth, upper / truth,
                    c["seconds"].get<double>());
      }
    EXPECT_GT(cages, 0) << scene;
    // verify.h5 holds the same bounds and a path from the cage pose out of the pose box.
    VerifyFile vf = read_verify(dir + "/verify.h5");
    ASSERT_FALSE(vf.directions.empty());
    ASSERT_FALSE(vf.directions[0].cages.empty());
    const VerifiedCage& c = vf.directions[0].cages[0];
    EXPECT_TRUE(c.found);
    EXPECT_GE(c.path.size(), 2u);
    EXPECT_EQ(c.path.front().x, c.pose.x);
    EXPECT_NEAR(c.escape_energy_upper,
                number(j["directions"][0]["cages"][0]["escape_energy_upper"]), 1e-8);
  }
}

TEST(Verify, CompleteCageHasNoEscapePathAndNoCageStaysEmpty) {
  test::TempDir tmp;
  const std::string s = test::data_path("scenes/ring-spinning");
  const std::string dir = synthesize(s + "/part.wkt", s + "/gripper.wkt", tmp.file("ring"), 25000);
  const auto r = verify(dir, "--time-limit 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json j = Json::parse(test::read_file(dir + "/verify.json"));
  // The complete cage (the part spinning inside the fingers) has no escape path. A finite cage
  // may be found too: the part resting in the notch on top of the two upper fingers, which
  // must climb over a finger's corner to leave (about 2.95 - 2.25 = 0.7); its path must then
  // bound it from above.
  int complete = 0;
  for (const Json& d : j["directions"])
    for (const Json& c : d["cages"]) {
      if (c["escape_energy"] == "inf") {
        ++complete;
        EXPECT_EQ(c["escape_energy_upper"], "none");
      } else {
        EXPECT_GT(number(c["y"]), 1.95) << "a finite cage must be on top of the fingers";
        EXPECT_LE(number(c["escape_energy"]), number(c["escape_energy_upper"]));
      }
    }
  EXPECT_GT(complete, 0);
  // rrtstar cannot find one either (a found path would be a broken bound, exit 4).
  EXPECT_EQ(verify(dir, "--time-limit 2 --planner rrtstar").exit_code, 0);

  const std::string w = test::data_path("scenes/ring-wide");
  const std::string wide = synthesize(w + "/part.wkt", w + "/gripper.wkt", tmp.file("wide"), 25000);
  const auto rw = verify(wide, "--time-limit 5");
  ASSERT_EQ(rw.exit_code, 0) << rw.output;
  for (const Json& d : Json::parse(test::read_file(wide + "/verify.json"))["directions"])
    for (const Json& c : d["cages"])
      EXPECT_LE(number(c["escape_energy"]), number(c["escape_energy_upper"]));
}

// Multiplies every lower bound of a run by `factor`: the cages files and summary.json.
void inflate(const std::string& dir, double factor) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("cages-", 0) != 0 || e.path().extension() != ".h5") continue;
    CagesFile cf = read_cages(e.path().string());
    for (DirectionCages& d : cf.directions)
      for (Cage& c : d.cages) c.escape_energy *= factor;
    write_cages(e.path().string(), cf);
  }
  Json s = Json::parse(test::read_file(dir + "/summary.json"));
  for (Json& d : s["directions"])
    for (Json& c : d["cages"])
      if (c["escape_energy"].is_number())
        c["escape_energy"] = c["escape_energy"].get<double>() * factor;
  test::write_file(dir + "/summary.json", s.dump(2));
}

TEST(Verify, InflatedLowerBoundIsCaught) {
  test::TempDir tmp;
  for (const char* scene : {"cup", "cup-low-wall"}) {
    const std::string s = test::data_path(std::string("scenes/") + scene);
    const std::string dir = synthesize(s + "/part.wkt", s + "/gripper.wkt", tmp.file(scene), 25000);
    inflate(dir, 1.2);
    for (const char* planner : {"lattice", "rrtstar"}) {  // rrtstar: seeded, 4 s is ample here
      const auto r = verify(dir, std::string("--time-limit 4 --planner ") + planner);
      EXPECT_EQ(r.exit_code, 4) << scene << " " << planner << ": " << r.output;
      EXPECT_NE(r.output.find("broken lower bound: direction 90 deg (rank 1), cage 1"),
                std::string::npos)
          << r.output;
      const Json j = Json::parse(test::read_file(dir + "/verify.json"));
      ASSERT_FALSE(j["broken"].empty());
      EXPECT_TRUE(j["directions"][0]["cages"][0]["broken"].get<bool>());
      EXPECT_GT(j["directions"][0]["cages"][0]["path_poses"].get<int>(), 1);
      VerifyFile vf = read_verify(dir + "/verify.h5");
      EXPECT_TRUE(vf.directions[0].cages[0].broken);
      EXPECT_FALSE(vf.directions[0].cages[0].path.empty());
    }
  }
}

TEST(Verify, UsageAndInputErrors) {
  test::TempDir tmp;
  EXPECT_EQ(verify(tmp.path(), "--planner nope").exit_code, 2);
  EXPECT_EQ(verify(tmp.path(), "--time-limit 0").exit_code, 2);
  EXPECT_EQ(verify(tmp.file("missing"), "").exit_code, 3);
  EXPECT_EQ(verify(tmp.path(), "").exit_code, 3);  // no summary.json
}

// ebcs-synthesize --verify: the interval lands in summary.json (per cage and for the best)
// and cages.csv, and is refreshed, not duplicated, by a second ebcs-verify.
TEST(Verify, SynthesizeVerifyMergesTheIntervalIntoTheRun) {
  test::TempDir tmp;
  const std::string out = tmp.file("run");
  const std::string scene = test::data_path("scenes/cup/");
  auto r = test::run_command(
      test::bin_path("ebcs-synthesize") + " --part " + scene + "part.wkt --gripper " + scene +
      "gripper.wkt --samples 15000 --quiet --verify --verify-time-limit 2 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto check = [&] {
    std::FILE* f = std::fopen((out + "/summary.json").c_str(), "r");
    ASSERT_NE(f, nullptr);
    Json s = Json::parse(f);
    std::fclose(f);
    ASSERT_TRUE(s["best"].is_object());
    const double lower = number(s["best"]["escape_energy"]),
                 upper = number(s["best"]["escape_energy_upper"]);
    EXPECT_LE(lower, upper);
    EXPECT_NEAR(upper, 3.5, 0.07);  // the cup's truth, within 2%
    for (const Json& d : s["directions"])
      for (const Json& c : d["cages"]) {
        ASSERT_TRUE(c.contains("escape_energy_upper"));
        EXPECT_EQ(c["verify_planner"], "lattice");
      }
    EXPECT_EQ(s["verify"]["broken"], 0);
    const std::string csv = test::read_file(out + "/cages.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    EXPECT_EQ(header.substr(header.rfind(',') + 1), "escape_energy_upper");
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), 12) << header;
  };
  check();
  ASSERT_EQ(verify(out, "--time-limit 2").exit_code, 0);
  check();
  // The verify options alone are refused (exit 2) and write nothing.
  r = test::run_command(test::bin_path("ebcs-synthesize") + " --part " + scene +
                        "part.wkt --gripper " + scene + "gripper.wkt --verify-time-limit 3 --out " +
                        tmp.file("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--verify-time-limit needs --verify"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("x")));
}

// obj1..obj7 in the parallel jaw, Barrett and Zymark grippers under gravity (20k samples, a
// short time limit; scripts/bench-verify.sh runs the 200k version): u- <= u+ on every cage.
TEST(Verify, RealPartsLowerBelowUpper) {
  test::TempDir tmp;
  for (const char* gripper : {"parallel_jaw_fig5", "barrett_fig5", "zymark_fig5"})
    for (int k = 1; k <= 7; ++k) {
      const std::string name = "obj" + std::to_string(k) + "-" + gripper;
      const std::string dir = synthesize(
          test::data_path("parts/obj" + std::to_string(k) + ".wkt"),
          test::data_path(std::string("grippers/") + gripper + ".wkt"), tmp.file(name), 20000);
      const auto r = verify(dir, "--time-limit 1");
      EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
      const Json j = Json::parse(test::read_file(dir + "/verify.json"));
      bool best = true;
      for (const Json& d : j["directions"])
        for (const Json& c : d["cages"]) {
          const double lower = number(c["escape_energy"]);
          const bool found = c["escape_energy_upper"] != "none";
          const double upper = found ? number(c["escape_energy_upper"]) : INFINITY;
          EXPECT_LE(lower, upper) << name << " cage " << c["cage_rank"];
          if (best)
            std::printf("%-28s best cage: u- %.4g u+ %s u+/u- %s (%.2f s)\n", name.c_str(), lower,
                        found ? std::to_string(upper).c_str() : "none",
                        found && lower > 0 && std::isfinite(lower)
                            ? std::to_string(upper / lower).c_str()
                            : "-",
                        c["seconds"].get<double>());
          best = false;
        }
      if (best) std::printf("%-28s no cage\n", name.c_str());
    }
}

}  // namespace
}  // namespace ebcs
