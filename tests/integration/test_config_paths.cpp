// The shipped configs work from any current folder: their paths are relative to the config
// file (common/util/cli.h, path_option), while command-line paths stay relative to the current
// folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

std::string q(const std::string& s) { return "'" + s + "'"; }

// The string value of `"key": "..."` in a JSON text ("" if absent).
std::string json_string(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": \"";
  const size_t p = json.find(k);
  if (p == std::string::npos) return "";
  const size_t b = p + k.size();
  return json.substr(b, json.find('"', b) - b);
}

TEST(ConfigPaths, DefaultExampleFromAnotherFolder) {
  test::TempDir cwd, out;
  const std::string cfg = test::source_path("configs/default-example.toml");
  auto r =
      test::run_command("cd " + q(cwd.path()) + " && " + q(test::bin_path("ebcs-synthesize")) +
                        " -q --config " + q(cfg) + " --samples 3000 --out " + q(out.file("run")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(test::file_exists(out.file("run/summary.json")));
  const std::string summary = test::read_file(out.file("run/summary.json"));
  // The config's "../examples/obj1.wkt" is the repository's examples/obj1.wkt.
  EXPECT_EQ(fs::weakly_canonical(json_string(summary, "part")),
            fs::weakly_canonical(test::source_path("examples/obj1.wkt")));
  EXPECT_EQ(fs::weakly_canonical(json_string(summary, "gripper")),
            fs::weakly_canonical(test::source_path("examples/parallel_jaw_fig5.wkt")));
  EXPECT_TRUE(fs::is_empty(cwd.path()));  // nothing written into the current folder
}

TEST(ConfigPaths, CommandLinePathsStayRelativeToTheCurrentFolder) {
  test::TempDir cwd;
  fs::create_directories(cwd.file("cfg"));
  // A config elsewhere that names only a part; the gripper and the output come from the
  // command line, relative to the current folder.
  test::write_file(cwd.file("cfg/run.toml"), "part = \"../shapes/part.wkt\"\nsamples = 500\n");
  fs::create_directories(cwd.file("shapes"));
  fs::copy_file(test::data_path("parts/obj2.wkt"), cwd.file("shapes/part.wkt"));
  fs::copy_file(test::data_path("grippers/parallel_jaw_fig5.wkt"), cwd.file("jaw.wkt"));
  auto r = test::run_command("cd " + q(cwd.path()) + " && " + q(test::bin_path("ebcs-sample")) +
                             " -q --config cfg/run.toml -g jaw.wkt -o samples.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(test::file_exists(cwd.file("samples.h5")));
  EXPECT_FALSE(test::file_exists(cwd.file("cfg/samples.h5")));
  // A command-line --part overrides the file's and is relative to the current folder: a
  // name that exists only under cfg/ is not found.
  fs::copy_file(test::data_path("parts/obj3.wkt"), cwd.file("cfg/only-here.wkt"));
  r = test::run_command("cd " + q(cwd.path()) + " && " + q(test::bin_path("ebcs-sample")) +
                        " -q --config cfg/run.toml -p only-here.wkt -g jaw.wkt -o other.h5");
  EXPECT_EQ(r.exit_code, 3) << r.output;
}

}  // namespace
}  // namespace ebcs
