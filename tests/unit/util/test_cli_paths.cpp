// Paths in a --config file are relative to the file's folder; command-line values and absolute
// paths are taken as written (common/util/cli.h, path_option).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/util/cli.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

std::string canonical_folder(const std::string& folder) {
  return fs::weakly_canonical(fs::path(folder)).string();
}

// Parses `args` (without the program name) with CLI11 as the executables do.
void parse(CLI::App& app, std::vector<std::string> args) {
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  app.parse(int(argv.size()), argv.data());
}

// A tool with path options --part, --out and a positional `input`, and a plain string option
// --name that must never be rewritten.
struct Tool {
  CLI::App app{"test tool", "tool"};
  CommonOptions common;
  std::string part, out, input, name;
  Tool() {
    add_common_options(app, common);
    path_option(app, app.add_option("--part,-p", part));
    path_option(app, app.add_option("--out,-o", out));
    path_option(app, app.add_option("input", input));
    app.add_option("--name", name);
  }
};

TEST(ResolveConfigPath, Rule) {
  EXPECT_EQ(resolve_config_path("p.wkt", "/no/such/folder/c.toml"), "/no/such/folder/p.wkt");
  EXPECT_EQ(resolve_config_path("../x/p.wkt", "/no/such/folder/c.toml"), "/no/such/x/p.wkt");
  EXPECT_EQ(resolve_config_path("./p.wkt", "/no/such/folder/c.toml"), "/no/such/folder/p.wkt");
  EXPECT_EQ(resolve_config_path("/abs/p.wkt", "/no/such/folder/c.toml"), "/abs/p.wkt");
  EXPECT_EQ(resolve_config_path("", "/no/such/folder/c.toml"), "");
}

TEST(ConfigPaths, RelativeValuesResolveAgainstTheConfigFolder) {
  test::TempDir a;
  fs::create_directories(a.file("cfg"));
  const std::string cfg = a.file("cfg/tool.toml");
  test::write_file(cfg,
                   "part = \"parts/p.wkt\"\n"
                   "out = \"../results/run\"\n"
                   "input = \"in.h5\"\n"
                   "name = \"not/a/path\"\n");
  Tool t;
  parse(t.app, {"--config", cfg});
  const std::string base = canonical_folder(a.path());
  EXPECT_EQ(t.part, base + "/cfg/parts/p.wkt");
  EXPECT_EQ(t.out, base + "/results/run");
  EXPECT_EQ(t.input, base + "/cfg/in.h5");
  EXPECT_EQ(t.name, "not/a/path");  // not a path option
}

TEST(ConfigPaths, AbsoluteValuesStay) {
  test::TempDir a;
  const std::string cfg = a.file("tool.toml");
  test::write_file(cfg, "part = \"/somewhere/else/p.wkt\"\n");
  Tool t;
  parse(t.app, {"--config", cfg});
  EXPECT_EQ(t.part, "/somewhere/else/p.wkt");
}

TEST(ConfigPaths, CommandLineValuesAreNotRewritten) {
  test::TempDir a;
  const std::string cfg = a.file("tool.toml");
  // The same relative string in the file and on the command line: only the file's is resolved.
  test::write_file(cfg, "part = \"p.wkt\"\nout = \"p.wkt\"\n");
  Tool t;
  parse(t.app, {"--config", cfg, "--part", "p.wkt", "x/in.h5"});
  EXPECT_EQ(t.part, "p.wkt");
  EXPECT_EQ(t.input, "x/in.h5");
  EXPECT_EQ(t.out, canonical_folder(a.path()) + "/p.wkt");
  // Without a config nothing is touched.
  Tool u;
  parse(u.app, {"--part", "../p.wkt", "-o", "o"});
  EXPECT_EQ(u.part, "../p.wkt");
  EXPECT_EQ(u.out, "o");
}

TEST(ConfigPaths, ConfigNamedRelativeToTheCurrentFolder) {
  test::TempDir a;
  fs::create_directories(a.file("cfg"));
  test::write_file(a.file("cfg/tool.toml"), "part = \"p.wkt\"\n");
  struct Cwd {  // back to the old folder however the test ends
    fs::path before = fs::current_path();
    ~Cwd() { fs::current_path(before); }
  } cwd;
  fs::current_path(a.path());
  Tool t;
  parse(t.app, {"--config", "cfg/tool.toml"});
  EXPECT_EQ(t.part, canonical_folder(a.path()) + "/cfg/p.wkt");
}

TEST(ConfigPaths, SubcommandSections) {
  test::TempDir a;
  const std::string cfg = a.file("tool.toml");
  test::write_file(cfg, "[make]\noutput = \"made.wkt\"\nlabel = \"made.wkt\"\n");
  CLI::App app{"test tool", "tool"};
  CommonOptions common;
  add_common_options(app, common);
  app.fallthrough();
  std::string output, label;
  CLI::App* make = app.add_subcommand("make", "");
  make->configurable();
  path_option(app, make->add_option("-o,--output", output));
  make->add_option("--label", label);
  parse(app, {"--config", cfg, "make"});
  EXPECT_EQ(output, canonical_folder(a.path()) + "/made.wkt");
  EXPECT_EQ(label, "made.wkt");
}

// The config files are read by toml++ (common/util/cli_config.cpp), as TOML is written: a '#'
// inside a quoted value is the value's, a value may span lines, a comment may follow it.
TEST(ConfigToml, ValuesAsTomlMeansThem) {
  test::TempDir a;
  const std::string cfg = a.file("tool.toml");
  test::write_file(cfg,
                   "name = \"run #3\"  # a comment after the value\n"
                   "part = '/abs/with # hash.wkt'\n");
  Tool t;
  parse(t.app, {"--config", cfg});
  EXPECT_EQ(t.name, "run #3");
  EXPECT_EQ(t.part, "/abs/with # hash.wkt");

  CLI::App app{"test tool", "tool"};
  CommonOptions common;
  add_common_options(app, common);
  std::vector<double> angles;
  double nu = 0;
  bool flag = false;
  app.add_option("--angles", angles);
  app.add_option("--nu", nu);
  app.add_flag("--flag", flag);
  test::write_file(cfg, "angles = [\n  60,   # the first\n  90.5,\n]\nnu = 1.1\nflag = true\n");
  parse(app, {"--config", cfg});
  EXPECT_EQ(angles, (std::vector<double>{60, 90.5}));
  EXPECT_EQ(nu, 1.1);  // the file's double exactly
  EXPECT_TRUE(flag);
}

// Not TOML: CLI::ConfigError naming the file, the line and the column (exit 2 in run_cli).
TEST(ConfigToml, SyntaxErrorsNameFileLineAndColumn) {
  test::TempDir a;
  const std::string cfg = a.file("tool.toml");
  for (const auto& [text, where] :
       std::vector<std::pair<std::string, std::string>>{{"name = \"x\"\npart = = 2\n", ":2:"},
                                                        {"name = \"x\"\nname = \"y\"\n", ":2:"},
                                                        {"\n\nname = \"unclosed\n", ":3:"}}) {
    test::write_file(cfg, text);
    Tool t;
    try {
      parse(t.app, {"--config", cfg});
      ADD_FAILURE() << "parsed: " << text;
    } catch (const CLI::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(cfg + where, 0), 0u) << m;
      EXPECT_NE(m.find("not valid TOML"), std::string::npos) << m;
    }
  }
}

TEST(ConfigPaths, PathOptionNeedsTheCommonOptions) {
  CLI::App app{"bare", "bare"};
  std::string p;
  EXPECT_THROW(path_option(app, app.add_option("--p", p)), std::logic_error);
}

}  // namespace
}  // namespace ebcs
