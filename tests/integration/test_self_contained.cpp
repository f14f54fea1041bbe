// The repository needs nothing outside itself (issue 13): no tracked file points at the old
// shared folder beside the checkout, and a copy of the committed tree, with none beside it, runs
// the default example from any current folder.
//
// Part (b) runs the executable already built from this checkout against the copy's configs
// and data rather than configuring and building the copy: a full build takes far longer than
// this suite's 35-minute budget allows. That still proves what matters here, that the
// committed configs and data are enough, since the executables read nothing but their inputs.
// Both parts need git and a git checkout; elsewhere (a tarball) they are skipped.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

std::string q(const std::string& s) { return "'" + s + "'"; }

std::string repo() { return fs::weakly_canonical(test::source_path("")).string(); }

bool in_git_checkout() {
  return test::run_command("git -C " + q(repo()) + " rev-parse --is-inside-work-tree").exit_code ==
         0;
}

// The string value of `"key": "..."` in a JSON text ("" if absent).
std::string json_string(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": \"";
  const size_t p = json.find(k);
  if (p == std::string::npos) return "";
  const size_t b = p + k.size();
  return json.substr(b, json.find('"', b) - b);
}

TEST(SelfContained, NoTrackedFileNamesTheSharedFolder) {
  if (!in_git_checkout()) GTEST_SKIP() << "not a git checkout";
  auto r = test::run_command("git -C " + q(repo()) + " ls-files");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The strings are assembled, so that this file does not contain them either (and needs no
  // exemption); every tracked file is checked.
  const std::string folder = std::string("sha") + "red";
  const std::vector<std::string> needles = {"../" + folder, folder + "/data", folder + "/scenes"};
  std::vector<std::string> offending;
  std::istringstream files(r.output);
  std::string f;
  size_t checked = 0;
  while (std::getline(files, f)) {
    if (f.empty()) continue;
    const std::string text = test::read_file(repo() + "/" + f);
    if (text.find('\0') != std::string::npos) continue;  // binary
    ++checked;
    for (const std::string& n : needles)
      if (text.find(n) != std::string::npos) {
        offending.push_back(f + " (" + n + ")");
        break;
      }
  }
  EXPECT_GT(checked, 50u);
  std::string list;
  for (const std::string& o : offending) list += "\n  " + o;
  EXPECT_TRUE(offending.empty()) << "tracked files that still name the old folder:" << list;
}

TEST(SelfContained, CommittedTreeRunsTheDefaultExampleAlone) {
  if (!in_git_checkout()) GTEST_SKIP() << "not a git checkout";
  test::TempDir tmp;
  const std::string copy = tmp.file("ebcs"), cwd = tmp.file("elsewhere"), out = tmp.file("out");
  fs::create_directories(copy);
  fs::create_directories(cwd);
  auto r = test::run_command("git -C " + q(repo()) + " archive HEAD | tar -x -C " + q(copy));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(test::file_exists(copy + "/configs/default-example.toml"));
  ASSERT_FALSE(test::file_exists(tmp.file(std::string("sha") + "red")));  // nothing beside the copy
  r = test::run_command("cd " + q(cwd) + " && " + q(test::bin_path("ebcs-synthesize")) +
                        " -q --config " + q(copy + "/configs/default-example.toml") +
                        " --samples 3000 --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(test::file_exists(out + "/summary.json"));
  const std::string summary = test::read_file(out + "/summary.json");
  const std::string inside = fs::weakly_canonical(copy).string() + "/";
  for (const char* key : {"part", "gripper"}) {
    const std::string p = fs::weakly_canonical(json_string(summary, key)).string();
    EXPECT_EQ(p.rfind(inside, 0), 0u) << key << " " << p << " is not inside the copy " << inside;
    EXPECT_TRUE(test::file_exists(p)) << p;
  }
}

}  // namespace
}  // namespace ebcs
