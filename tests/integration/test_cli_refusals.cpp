// A CLI that never surprises (issue 13): options that do not fit the mode and numbers out of
// range are refused with exit 2 and a message naming the option and the allowed values, before
// anything is written; config errors name the file, the line and the key and suggest the
// nearest key; unknown options suggest the nearest one; reruns with fewer directions remove
// the stale files; summary.json reports each direction's files and reuse, and its stage
// times add up to the total.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

std::string q(const std::string& s) { return "'" + s + "'"; }
std::string synth() {
  return test::bin_path("ebcs-synthesize") + " -p " + q(test::data_path("parts/obj1.wkt")) +
         " -g " + q(test::data_path("grippers/parallel_jaw_fig5.wkt"));
}

void expect_refused(const std::string& command, const std::string& message,
                    const std::string& out) {
  SCOPED_TRACE(command);
  const auto r = test::run_command(command + " 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos)
      << "expected '" << message << "' in: " << r.output;
  EXPECT_FALSE(fs::exists(out)) << "a refused command line wrote " << out;
}

TEST(CliRefusals, OptionsThatDoNotFitTheMode) {
  test::TempDir dir;
  const std::string out = dir.file("run");
  const std::string s = synth() + " -n 2000 -o " + q(out) + " ";
  expect_refused(s + "--angles 60,90", "--angles is for --mode push", out);
  expect_refused(s + "--mode gravity --directions 3", "are for --mode push", out);
  expect_refused(s + "--angle-limit 30", "are for --mode push", out);
  expect_refused(s + "--center 80", "are for --mode push", out);
  expect_refused(s + "--mode push --direction 80", "--direction is for --mode gravity", out);
  expect_refused(s + "--mode push --angles 60,90 --directions 3", "--angles cannot be combined",
                 out);
  expect_refused(s + "--mode push --angles 60,90 --angle-limit 10", "--angles cannot be combined",
                 out);
  expect_refused(s + "--mode push --angles 60,90 --center 10", "--angles cannot be combined", out);
  expect_refused(s + "--mode push --angle-limit 180", "--angle-limit must be in [0, 180), got 180",
                 out);
  expect_refused(s + "--mode push --angle-limit -1", "--angle-limit must be in [0, 180), got -1",
                 out);
  expect_refused(s + "--mode push --angles 60,90,60", "same direction twice (60 and 60)", out);
  expect_refused(s + "--mode push --angles 90,450", "same direction twice (90 and 450)", out);
  expect_refused(s + "--mode push --directions 3 --angle-limit 0", "same direction 3 times", out);
  expect_refused(s + "--mode sideways", "--mode", out);
}

TEST(CliRefusals, NumbersOutOfRange) {
  test::TempDir dir;
  const std::string out = dir.file("run");
  const std::string s = synth() + " -o " + q(out) + " ";
  expect_refused(s + "--samples 0", "--samples must be an integer >= 1, got 0", out);
  expect_refused(s + "--samples 2.5", "--samples must be an integer >= 1, got 2.5", out);
  expect_refused(s + "--samples many", "--samples must be an integer >= 1, got 'many'", out);
  expect_refused(s + "--nu 1.5", "--nu must be in (0, 1], got 1.5", out);
  expect_refused(s + "--nu 0", "--nu must be in (0, 1], got 0", out);
  expect_refused(s + "--eps -1e-3", "--eps must be >= 0, got -0.001", out);
  expect_refused(s + "--theta-scale-factor -1", "--theta-scale-factor must be >= 0, got -1", out);
  expect_refused(s + "--theta-scale -2", "--theta-scale must be >= 0, got -2", out);
  expect_refused(s + "--force-bound 0", "--force-bound must be > 0, got 0", out);
  expect_refused(s + "--min-energy -1", "--min-energy must be >= 0, got -1", out);
  expect_refused(s + "--min-energy inf", "--min-energy must be >= 0, got inf", out);
  expect_refused(s + "--min-energy 1e400", "--min-energy must be >= 0, got inf",
                 out);  // no 309 digits
  expect_refused(s + "--top -1", "--top must be an integer >= 0, got -1", out);
  expect_refused(s + "--threads -1", "--threads must be an integer >= 0, got -1", out);
  expect_refused(s + "--mode push --directions 0", "--directions must be an integer >= 1, got 0",
                 out);
  expect_refused(s + "--direction nan", "--direction must be a finite number, got nan", out);
  expect_refused(s + "--mode push --angles 60,inf", "--angles must be a finite number, got inf",
                 out);
  expect_refused(s + "--rotation-center 0,inf",
                 "--rotation-center must be a finite number, got inf", out);

  // The stages and ebcs-gripper check theirs the same way.
  const std::string o = " -o " + q(dir.file("x.h5"));
  const std::string sample = test::bin_path("ebcs-sample") + " -p " +
                             q(test::data_path("parts/obj1.wkt")) + " -g " +
                             q(test::data_path("grippers/parallel_jaw_fig5.wkt")) + o;
  expect_refused(sample + " --nu 2", "--nu must be in (0, 1], got 2", dir.file("x.h5"));
  expect_refused(sample + " --max-attempts -5", "--max-attempts must be an integer >= 0, got -5",
                 dir.file("x.h5"));
  expect_refused(test::bin_path("ebcs-triangulate") + " in.h5" + o + " --frame-margin 20",
                 "--frame-margin must be in [0.001, 10], got 20", dir.file("x.h5"));
  expect_refused(test::bin_path("ebcs-filtration") + " in.h5" + o + " --force-bound -1",
                 "--force-bound must be > 0, got -1", dir.file("x.h5"));
  expect_refused(test::bin_path("ebcs-persistence") + " a.h5 b.h5" + o + " --min-energy -1",
                 "--min-energy must be >= 0, got -1", dir.file("x.h5"));
  expect_refused(test::bin_path("ebcs-gripper") + " discs --radius 1 --ring 0 --ring-radius 2" + o,
                 "--ring must be an integer >= 1, got 0", dir.file("x.h5"));
  expect_refused(test::bin_path("ebcs-gripper") +
                     " parallel-jaw --jaw-width 3 --jaw-height -1 --opening 2" + o,
                 "--jaw-height must be > 0, got -1", dir.file("x.h5"));
}

TEST(CliRefusals, UnknownOptionsSuggestTheNearest) {
  test::TempDir dir;
  const std::string out = dir.file("run");
  expect_refused(synth() + " -o " + q(out) + " --sampels 10",
                 "unknown option --sampels (did you mean --samples?)", out);
  expect_refused(synth() + " -o " + q(out) + " --min-enrgy 1",
                 "unknown option --min-enrgy (did you mean --min-energy?)", out);
  expect_refused(test::bin_path("ebcs-gripper") + " paralel-jaw -o " + q(out),
                 "unexpected argument 'paralel-jaw' (did you mean parallel-jaw?)", out);
}

TEST(CliRefusals, ConfigErrorsNameFileLineKeyAndSuggest) {
  test::TempDir dir;
  const std::string out = dir.file("run");
  const std::string cfg = dir.file("run.toml");
  test::write_file(cfg, "# a comment\nsamples = 2000\n\nmin-enrgy = 0.5\n");
  expect_refused(synth() + " -o " + q(out) + " --config " + q(cfg),
                 cfg + ":4: unknown key 'min-enrgy' (did you mean 'min-energy'?)", out);
  // A value out of range in the file: the file, the line, the key and the range.
  test::write_file(cfg, "samples = 2000\nnu = 1.5\n");
  expect_refused(synth() + " -o " + q(out) + " --config " + q(cfg),
                 cfg + ":2: key 'nu': --nu must be in (0, 1], got 1.5", out);
  // The command line wins, and its value is the one named.
  const auto r =
      test::run_command(synth() + " -o " + q(out) + " --config " + q(cfg) + " --nu 3 2>&1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--nu must be in (0, 1], got 3"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(cfg + ":2"), std::string::npos) << r.output;
  // A mode mismatch that comes from the file is refused too.
  test::write_file(cfg, "mode = \"push\"\ndirections = 3\n");
  expect_refused(synth() + " -o " + q(out) + " --config " + q(cfg) + " --angles 60,90",
                 "--angles cannot be combined", out);
  // Sections: an unknown one, and an unknown key in a known one (ebcs-gripper).
  test::write_file(cfg, "[parallel-jaww]\njaw-width = 3\n");
  expect_refused(test::bin_path("ebcs-gripper") + " --config " + q(cfg),
                 cfg + ":1: unknown section 'parallel-jaww' (did you mean 'parallel-jaw'?)", out);
  test::write_file(
      cfg, "[parallel-jaw]\njaw-width = 3\njaw-hieght = 2\nopening = 1\noutput = \"x.wkt\"\n");
  expect_refused(test::bin_path("ebcs-gripper") + " --config " + q(cfg),
                 cfg + ":3: unknown key 'jaw-hieght' (did you mean 'jaw-height'?)", out);
  EXPECT_FALSE(fs::exists(dir.file("x.wkt")));
  // Not TOML at all: the file, the line and the column (toml++'s reading).
  test::write_file(cfg, "samples = 2000\nnu = = 0.9\n");
  expect_refused(synth() + " -o " + q(out) + " --config " + q(cfg), cfg + ":2:", out);
  expect_refused(synth() + " -o " + q(out) + " --config " + q(cfg), "not valid TOML", out);
}

nlohmann::json summary(const std::string& dir) {
  return nlohmann::json::parse(test::read_file(dir + "/summary.json"));
}

TEST(CliRefusals, FewerDirectionsRemoveStaleFilesAndReuseIsPerDirection) {
  test::TempDir dir;
  const std::string out = dir.file("run");
  const std::string s = synth() + " -q -n 3000 --min-energy 0.05 -o " + q(out) + " --mode push ";
  auto r = test::run_command(s + "--angles 60,90,120");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(fs::exists(out + "/filtration-" + std::to_string(k) + ".h5"));
    EXPECT_TRUE(fs::exists(out + "/cages-" + std::to_string(k) + ".h5"));
  }
  nlohmann::json j = summary(out);
  ASSERT_EQ(j["directions"].size(), 3u);
  for (const auto& d : j["directions"]) {
    // Each direction names its files; the angle order gives k.
    const double a = d["angle_deg"].get<double>();
    const int k = a == 60 ? 0 : a == 90 ? 1 : 2;
    EXPECT_EQ(d["files"]["filtration"], "filtration-" + std::to_string(k) + ".h5");
    EXPECT_EQ(d["files"]["cages"], "cages-" + std::to_string(k) + ".h5");
  }
  // Two of the three again (60 and 90 are k = 0 and 1 as before): reused; k = 2 removed.
  r = test::run_command(s + "--angles 60,90");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out + "/filtration-2.h5"));
  EXPECT_FALSE(fs::exists(out + "/cages-2.h5"));
  j = summary(out);
  EXPECT_EQ(j["reused"]["persistence"], true);
  ASSERT_EQ(j["reused"]["directions"].size(), 2u);
  for (const auto& d : j["reused"]["directions"]) {
    EXPECT_EQ(d["filtration"], true);
    EXPECT_EQ(d["persistence"], true);
  }
  // 60 stays, 100 is new: reuse is reported per direction.
  r = test::run_command(s + "--angles 60,100");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = summary(out);
  EXPECT_EQ(j["reused"]["filtration"], false);
  EXPECT_EQ(j["reused"]["directions"][0],
            (nlohmann::json{{"angle_deg", 60}, {"filtration", true}, {"persistence", true}}));
  EXPECT_EQ(j["reused"]["directions"][1],
            (nlohmann::json{{"angle_deg", 100}, {"filtration", false}, {"persistence", false}}));
  // Gravity, one direction: "reused" is the four stages only, as it always was.
  r = test::run_command(synth() + " -q -n 3000 -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = summary(out);
  EXPECT_EQ(j["reused"].size(), 4u) << j["reused"];
  EXPECT_FALSE(fs::exists(out + "/cages-1.h5"));
}

TEST(CliRefusals, StageTimesAddUpToTheTotal) {
  test::TempDir dir;
  const std::string out = dir.file("run");
  for (const std::string& extra :
       {"", " --mode push --directions 3 --angle-limit 30 --center 90"}) {
    for (int run = 0; run < 2; ++run) {  // computed, then reused
      const auto r = test::run_command(synth() + " -q -n 3000 -o " + q(out) + extra);
      ASSERT_EQ(r.exit_code, 0) << r.output;
      const nlohmann::json t = summary(out)["timings_s"];
      ASSERT_TRUE(t.contains("total") && t.contains("other")) << t;
      double sum = 0;
      for (const auto& [k, v] : t.items())
        if (k != "total") {
          EXPECT_GE(v.get<double>(), 0) << k;
          sum += v.get<double>();
        }
      EXPECT_NEAR(sum, t["total"].get<double>(), 1e-6 + 1e-6 * t["total"].get<double>()) << t;
    }
  }
}

TEST(CliRefusals, QuietSilencesStderrButNotTheResults) {
  test::TempDir dir;
  const std::string out = dir.file("run");
  // (In a subshell: run_command adds its own 2>&1.)
  const auto r = test::run_command("(" + synth() + " -q -n 2000 -o " + q(out) + " 2>" +
                                   q(dir.file("err")) + ")");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::read_file(dir.file("err")), "");
  EXPECT_NE(r.output.find("escape_energy"), std::string::npos) << r.output;  // the table
  // Without -q, stderr is a file here: plain progress lines, no bar.
  const auto v = test::run_command("(EBCS_PROGRESS_INTERVAL=0 " + synth() + " -n 2000 --force -o " +
                                   q(out) + " 2>" + q(dir.file("err")) + ")");
  ASSERT_EQ(v.exit_code, 0) << v.output;
  const std::string err = test::read_file(dir.file("err"));
  EXPECT_NE(err.find("ebcs-synthesize: sampling done (2000/2000)"), std::string::npos) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos) << err;
  EXPECT_NE(err.find("results in"), std::string::npos) << err;
}

}  // namespace
}  // namespace ebcs
