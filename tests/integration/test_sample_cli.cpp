// ebcs-sample end to end: determinism across thread counts, exit codes, bad inputs (exit 3, a
// message naming the file and the problem, no output), --config, and crash safety (a run
// killed with SIGKILL never leaves a file that read_samples accepts). Also read_samples on
// truncated and foreign files.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "common/io/hdf5_file.h"
#include "common/io/samples_file.h"
#include "common/util/errors.h"
#include "support/sample_compare.h"
#include "support/test_support.h"

extern char** environ;

namespace ebcs {
namespace {

namespace fs = std::filesystem;

std::string exe() { return test::bin_path("ebcs-sample"); }
std::string part(const std::string& name = "obj1") {
  return test::data_path("parts/" + name + ".wkt");
}
std::string jaw() { return test::data_path("grippers/parallel_jaw_fig5.wkt"); }
std::string q(const std::string& s) { return "'" + s + "'"; }

void expect_same_samples(const SampleSet& a, const SampleSet& b) {
  ASSERT_EQ(a.size(), b.size());
  test::expect_same_sample_arrays(a, b);
  EXPECT_EQ(a.attempts, b.attempts);
  EXPECT_EQ(a.params.seed, b.params.seed);
  EXPECT_EQ(a.params.samples, b.params.samples);
  EXPECT_EQ(a.params.radius_bound, b.params.radius_bound);
  EXPECT_EQ(samples_content_sha256(a), samples_content_sha256(b));
}

std::vector<std::string> folder_entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().string());
  return out;
}

TEST(SampleCli, SameSeedAnyThreadCount) {
  test::TempDir dir;
  const std::string a = dir.file("t1.h5"), b = dir.file("t2.h5");
  const std::string base =
      exe() + " -q -p " + q(part("obj4")) + " -g " + q(jaw()) + " --samples 40000 --seed 42";
  auto r1 = test::run_command(base + " --threads 1 -o " + q(a));
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  EXPECT_EQ(r1.output, "");  // --quiet
  auto r2 = test::run_command(base + " --threads 2 -o " + q(b));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const SampleSet s1 = read_samples(a), s2 = read_samples(b);
  EXPECT_EQ(s1.size(), 40000u);
  expect_same_samples(s1, s2);
  EXPECT_EQ(s1.threads, 1);
  EXPECT_EQ(s2.threads, 2);
  // Only the outputs are left (temporary files were renamed).
  EXPECT_EQ(folder_entries(dir.path()).size(), 2u);

  // A different seed gives different samples.
  auto r3 = test::run_command(exe() + " -q -p " + q(part("obj4")) + " -g " + q(jaw()) +
                              " --samples 40000 --seed 43 --threads 2 -o " + q(dir.file("t3.h5")));
  ASSERT_EQ(r3.exit_code, 0) << r3.output;
  EXPECT_NE(read_samples(dir.file("t3.h5")).x, s1.x);
}

TEST(SampleCli, ExitCodes) {
  test::TempDir dir;
  const std::string out = dir.file("x.h5");
  const std::string ok = " -q -p " + q(part()) + " -g " + q(jaw()) + " -o " + q(out);
  EXPECT_EQ(test::run_command(exe() + " --help").exit_code, 0);
  auto v = test::run_command(exe() + " --version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("ebcs-sample"), std::string::npos) << v.output;
  EXPECT_EQ(test::run_command(exe() + ok + " --no-such-option").exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + ok + " --samples 0").exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + ok + " --samples many").exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + ok + " --radius-bound median").exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + ok + " --depth-backend mpr").exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + ok + " --threads -1").exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + " -q -p " + q(part()) + " -g " + q(jaw())).exit_code, 2);
  EXPECT_EQ(test::run_command(exe()).exit_code, 2);
  EXPECT_FALSE(test::file_exists(out));
  EXPECT_TRUE(folder_entries(dir.path()).empty());
}

struct BadInput {
  std::string name, text, problem;  // problem: a phrase the message must contain
};

TEST(SampleCli, BadInputsExit3WithoutOutput) {
  const std::vector<BadInput> bad = {
      {"not_wkt.wkt", "this is not a polygon\n", "not WKT"},
      {"two_vertices.wkt", "POLYGON((0 0, 1 0, 0 0, 1 0))", "fewer than 3 distinct"},
      {"bowtie.wkt", "POLYGON((0 0, 2 2, 2 0, 0 2, 0 0))", "self-intersecting"},
      {"zero_area.wkt", "POLYGON((0 0, 1 1, 2 2, 3 3, 0 0))", "zero area"},
      {"nan.wkt", "POLYGON((0 0, 1 0, nan 1, 0 1, 0 0))", "non-finite"},
      {"empty.wkt", "POLYGON EMPTY", "empty geometry"},
  };
  test::TempDir dir;
  const std::string out = dir.file("out.h5");
  auto run_bad = [&](const std::string& part_file, const std::string& gripper_file,
                     const std::string& problem) {
    SCOPED_TRACE(part_file + " / " + gripper_file);
    auto r = test::run_command(exe() + " -q -p " + q(part_file) + " -g " + q(gripper_file) +
                               " --samples 100 -o " + q(out));
    EXPECT_EQ(r.exit_code, 3) << r.output;
    const std::string& named = part_file == part() ? gripper_file : part_file;
    EXPECT_NE(r.output.find(named), std::string::npos)
        << "message does not name the file: " << r.output;
    EXPECT_NE(r.output.find(problem), std::string::npos)
        << "message does not say '" << problem << "': " << r.output;
    EXPECT_FALSE(test::file_exists(out));
  };
  for (const BadInput& b : bad) {
    const std::string f = dir.file(b.name);
    test::write_file(f, b.text);
    run_bad(f, jaw(), b.problem);   // as the part
    run_bad(part(), f, b.problem);  // as the gripper
  }
  run_bad(dir.file("missing.wkt"), jaw(), "cannot open");
  run_bad(part(), dir.file("missing.wkt"), "cannot open");
  // Nothing but the inputs is left in the folder (no temporary files either).
  EXPECT_EQ(folder_entries(dir.path()).size(), bad.size());
}

TEST(SampleCli, FailedRunKeepsExistingOutput) {
  test::TempDir dir;
  const std::string out = dir.file("keep.h5");
  const std::string bowtie = dir.file("bowtie.wkt");
  test::write_file(bowtie, "POLYGON((0 0, 2 2, 2 0, 0 2, 0 0))");
  // A previous good output survives byte for byte.
  auto r = test::run_command(exe() + " -q -p " + q(part()) + " -g " + q(jaw()) +
                             " --samples 500 -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string before = test::read_file(out);
  r = test::run_command(exe() + " -q -p " + q(bowtie) + " -g " + q(jaw()) + " -o " + q(out));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(test::read_file(out), before);
  EXPECT_EQ(read_samples(out).size(), 500u);
  // So does an arbitrary file, also after a missing-input failure.
  test::write_file(out, "precious\n");
  r = test::run_command(exe() + " -q -p " + q(dir.file("nope.wkt")) + " -g " + q(jaw()) + " -o " +
                        q(out));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(test::read_file(out), "precious\n");
  EXPECT_EQ(folder_entries(dir.path()).size(), 2u);
}

TEST(SampleCli, ConfigFileSetsOptions) {
  test::TempDir dir;
  const std::string cfg = dir.file("sample.toml");
  const std::string from_cfg = dir.file("cfg.h5");
  test::write_file(cfg,
                   "# ebcs-sample options\n"
                   "part = \"" +
                       part("obj2") +
                       "\"\n"
                       "gripper = \"" +
                       jaw() +
                       "\"\n"
                       "samples = 1234\n"
                       "seed = 99\n"
                       "radius-bound = \"rho\"\n"
                       "nu = 0.9\n"
                       "quiet = true\n"
                       "output = \"" +
                       from_cfg + "\"\n");
  auto r = test::run_command(exe() + " --config " + q(cfg));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string cmd = dir.file("cmd.h5");
  r = test::run_command(exe() + " -q -p " + q(part("obj2")) + " -g " + q(jaw()) +
                        " --samples 1234 --seed 99 --radius-bound rho --nu 0.9 -o " + q(cmd));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const SampleSet a = read_samples(from_cfg), b = read_samples(cmd);
  EXPECT_EQ(a.size(), 1234u);
  EXPECT_EQ(a.params.seed, 99u);
  EXPECT_EQ(a.params.nu, 0.9);
  EXPECT_EQ(a.params.radius_bound, "rho");
  expect_same_samples(a, b);

  // The command line overrides the file.
  const std::string over = dir.file("over.h5"), cmd2 = dir.file("cmd2.h5");
  r = test::run_command(exe() + " --config " + q(cfg) + " --seed 5 -o " + q(over));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command(exe() + " -q -p " + q(part("obj2")) + " -g " + q(jaw()) +
                        " --samples 1234 --seed 5 --radius-bound rho --nu 0.9 -o " + q(cmd2));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const SampleSet c = read_samples(over);
  EXPECT_EQ(c.params.seed, 5u);
  expect_same_samples(c, read_samples(cmd2));
  EXPECT_NE(c.x, a.x);

  // A missing config file is a usage error.
  EXPECT_EQ(test::run_command(exe() + " --config " + q(dir.file("absent.toml")) + " -p " +
                              q(part()) + " -g " + q(jaw()) + " -o " + q(dir.file("z.h5")))
                .exit_code,
            2);
  EXPECT_FALSE(test::file_exists(dir.file("z.h5")));
}

// Starts ebcs-sample in the background (stdout/stderr to /dev/null); returns its pid.
pid_t spawn_sample(const std::vector<std::string>& args) {
  std::vector<std::string> all = {exe()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Kills pid with SIGKILL and reaps it; returns true if it was killed (not already exited).
bool kill_and_reap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

// Whatever a killed run left in `dir`: nothing at `out` that read_samples accepts, and no
// leftover temporary file that it accepts either.
void expect_nothing_readable(const std::string& dir, const std::string& out) {
  EXPECT_FALSE(test::file_exists(out) &&
               [&] {
                 try {
                   read_samples(out);
                   return true;
                 } catch (const InputError&) {
                   return false;
                 }
               }())
      << out << " is readable after SIGKILL";
  for (const std::string& f : folder_entries(dir)) {
    SCOPED_TRACE(f);
    EXPECT_THROW(read_samples(f), InputError);
  }
}

TEST(SampleCli, SigkillLeavesNoReadableOutput) {
  const std::vector<std::string> args = {"-q",        "-p", part(),      "-g",     jaw(),
                                         "--threads", "2",  "--samples", "2000000"};
  for (int delay_ms : {500, 750, 1000}) {
    SCOPED_TRACE("kill after " + std::to_string(delay_ms) + " ms");
    test::TempDir dir;
    const std::string out = dir.file("big.h5");
    std::vector<std::string> a = args;
    a.insert(a.end(), {"-o", out});
    const pid_t pid = spawn_sample(a);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    EXPECT_TRUE(kill_and_reap(pid)) << "the run ended before it was killed";
    EXPECT_FALSE(test::file_exists(out));
    expect_nothing_readable(dir.path(), out);
  }
}

// Kill while the file is being written: wait for the temporary file to appear (the samples
// are drawn; write_samples has started), then kill at a few points of the write.
TEST(SampleCli, SigkillWhileWritingLeavesNoReadableOutput) {
  int caught_writing = 0;
  for (int extra_us : {0, 2000, 10000, 30000}) {
    SCOPED_TRACE("kill " + std::to_string(extra_us) + " us after the temporary file appeared");
    test::TempDir dir;
    const std::string out = dir.file("w.h5");
    const pid_t pid = spawn_sample(
        {"-q", "-p", part(), "-g", jaw(), "--threads", "2", "--samples", "250000", "-o", out});
    ASSERT_GT(pid, 0);
    bool temp_seen = false;
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(25)) {
      for (const std::string& f : folder_entries(dir.path()))
        if (f != out) temp_seen = true;
      if (temp_seen || test::file_exists(out)) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (temp_seen) std::this_thread::sleep_for(std::chrono::microseconds(extra_us));
    const bool killed = kill_and_reap(pid);
    if (killed && temp_seen && test::file_exists(out)) {
      // The rename happened before the kill landed (the process was still exiting): then
      // the file there is the whole one, and no temporary file is left readable.
      EXPECT_EQ(read_samples(out).size(), 250000u);
      for (const std::string& f : folder_entries(dir.path()))
        if (f != out) EXPECT_THROW(read_samples(f), InputError) << f;
    } else if (killed && temp_seen) {
      ++caught_writing;
      expect_nothing_readable(dir.path(), out);
    } else if (!killed) {
      // It finished first: then the file is whole.
      EXPECT_EQ(read_samples(out).size(), 250000u);
    }
  }
  EXPECT_GT(caught_writing, 0) << "never killed a run during its write";
}

class ReadSamples : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    auto r = test::run_command(exe() + " -q -p " + q(part("obj3")) + " -g " + q(jaw()) +
                               " --samples 20000 -o " + q(dir_->file("real.h5")));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static test::TempDir* dir_;
};
test::TempDir* ReadSamples::dir_ = nullptr;

TEST_F(ReadSamples, RefusesTruncatedCopies) {
  const std::string real = dir_->file("real.h5");
  const SampleSet s = read_samples(real);  // the original is fine
  EXPECT_EQ(s.size(), 20000u);
  const std::string bytes = test::read_file(real);
  ASSERT_GT(bytes.size(), 4096u);
  for (size_t len : {size_t(0), size_t(8), size_t(512), bytes.size() / 4, bytes.size() / 2,
                     bytes.size() * 9 / 10, bytes.size() - 1}) {
    SCOPED_TRACE("truncated to " + std::to_string(len) + " of " + std::to_string(bytes.size()));
    const std::string t = dir_->file("trunc" + std::to_string(len) + ".h5");
    test::write_file(t, bytes.substr(0, len));
    try {
      read_samples(t);
      ADD_FAILURE() << "read_samples accepted a truncated file";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(t), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
}

TEST_F(ReadSamples, RefusesForeignFiles) {
  auto expect_refused = [](const std::string& path) {
    SCOPED_TRACE(path);
    try {
      read_samples(path);
      ADD_FAILURE() << "read_samples accepted " << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  };
  auto write_h5 = [](const std::string& path, const std::string& format, int64_t version) {
    h5::File f = h5::File::create(path);
    f.set_format(format, version);
    f.write("poses", std::vector<double>(30, 0.5), 3);
    f.mark_complete();
    f.close();
  };
  write_h5(dir_->file("other.h5"), "ebcs-other", 1);
  expect_refused(dir_->file("other.h5"));
  write_h5(dir_->file("newer.h5"), kSamplesFormat, kSamplesFormatVersion + 1);
  expect_refused(dir_->file("newer.h5"));
  // Right format, but not a complete samples file.
  write_h5(dir_->file("partial.h5"), kSamplesFormat, kSamplesFormatVersion);
  expect_refused(dir_->file("partial.h5"));
  test::write_file(dir_->file("text.h5"), "POLYGON((0 0, 1 0, 0 1, 0 0))\n");
  expect_refused(dir_->file("text.h5"));
  expect_refused(dir_->file("missing.h5"));
}

}  // namespace
}  // namespace ebcs
