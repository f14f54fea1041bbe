// What the executables do on the output side (issue 14): a full disk is a clean failure (exit
// 1 with the message, never a signal, nothing half written, earlier files intact); output
// paths are checked before any work; one writer per run folder (a second run waits or
// refuses naming the holder's pid); and a run folder never shows a summary that disagrees with
// its stage files, even when a rerun with new parameters fails midway.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/io/samples_file.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string q(const std::string& s) { return "'" + s + "'"; }
std::string bin(const std::string& exe) { return q(test::bin_path(exe)); }
std::string obj1() { return q(test::data_path("parts/obj1.wkt")); }
std::string jaw() { return q(test::data_path("grippers/parallel_jaw_fig5.wkt")); }
std::string sample_cmd(int64_t n, const std::string& out, int seed = 1) {
  return bin("ebcs-sample") + " -q -p " + obj1() + " -g " + jaw() + " -n " + std::to_string(n) +
         " --seed " + std::to_string(seed) + " -o " + q(out);
}
std::string synth_cmd(int64_t n, const std::string& out, int seed = 1) {
  return bin("ebcs-synthesize") + " -p " + obj1() + " -g " + jaw() + " -n " + std::to_string(n) +
         " --seed " + std::to_string(seed) + " -o " + q(out);
}

// A tmpfs mounted at `dir` for the object's lifetime (CI runs as root); mounted() is false
// where mount is refused, and the test is skipped saying why.
class Tmpfs {
 public:
  Tmpfs(const std::string& dir, const std::string& options) : dir_(dir) {
    fs::create_directories(dir);
    const auto r = test::run_command("mount -t tmpfs -o " + options + " tmpfs " + q(dir));
    mounted_ = r.exit_code == 0;
    why_ = r.output;
  }
  ~Tmpfs() {
    if (mounted_ && test::run_command("umount " + q(dir_)).exit_code != 0)
      test::run_command("umount -l " + q(dir_));
  }
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }

 private:
  std::string dir_, why_;
  bool mounted_ = false;
};

// Temporary files of AtomicOutput (".<name>.tmp.<host>.<pid>.<hex>") left in `dir`.
std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.find(".tmp.") != std::string::npos) out.push_back(e.path().string());
  }
  return out;
}

// A full disk: exit 1 (never a signal), the message names the output and "No space", no
// temporary file is left, and what was in the folder before is byte for byte unchanged.
void expect_clean_enospc(const std::string& command, const std::string& file,
                         const std::string& dir, const std::map<std::string, std::string>& before) {
  SCOPED_TRACE(command);
  const auto r = test::run_command(command);
  EXPECT_EQ(r.exit_code, 1) << "(128 + n is signal n) " << r.output;
  EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("No space"), std::string::npos) << r.output;
  EXPECT_EQ(temporaries(dir), std::vector<std::string>());
  for (const auto& [path, bytes] : before)
    EXPECT_TRUE(test::read_file(path) == bytes) << path << " changed";
}

TEST(OutputSafety, DiskFullInAStageIsACleanFailure) {
  test::TempDir tmp;
  const std::string small = tmp.file("small"), mnt = tmp.file("mnt");
  fs::create_directories(small);
  const auto r = test::run_command(sample_cmd(300, small + "/samples.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(test::run_command(bin("ebcs-triangulate") + " -q " + q(small + "/samples.h5") + " -o " +
                              q(small + "/complex.h5"))
                .exit_code,
            0);
  Tmpfs fs1(mnt, "size=1m");
  if (!fs1.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << fs1.why();
  // Earlier outputs in the folder: a samples file at the very path that fails next.
  test::write_file(mnt + "/earlier.txt", "written before\n");
  ASSERT_EQ(test::run_command(sample_cmd(300, mnt + "/s.h5")).exit_code, 0);
  const std::map<std::string, std::string> before = {
      {mnt + "/earlier.txt", test::read_file(mnt + "/earlier.txt")},
      {mnt + "/s.h5", test::read_file(mnt + "/s.h5")}};
  // About 1 MB of samples, 3.6 MB of complex, 1.9 MB of filtration: none fits.
  expect_clean_enospc(sample_cmd(20000, mnt + "/s.h5", 2), "s.h5", mnt, before);
  expect_clean_enospc(
      bin("ebcs-triangulate") + " -q " + q(small + "/samples.h5") + " -o " + q(mnt + "/c.h5"),
      "c.h5", mnt, before);
  expect_clean_enospc(
      bin("ebcs-filtration") + " -q " + q(small + "/complex.h5") + " -o " + q(mnt + "/f.h5"),
      "f.h5", mnt, before);
  EXPECT_FALSE(fs::exists(mnt + "/c.h5"));
  EXPECT_EQ(read_samples(mnt + "/s.h5").size(), 300u);  // the earlier file still reads
}

TEST(OutputSafety, DiskFullInSynthesizeIsACleanFailure) {
  test::TempDir tmp;
  const std::string mnt = tmp.file("mnt"), run = mnt + "/run";
  Tmpfs fs1(mnt, "size=8m");
  if (!fs1.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << fs1.why();
  test::write_file(mnt + "/earlier.txt", "written before\n");
  // A first run fits (about 5.6 MB); a rerun with more samples needs a 7.9 MB complex.
  auto r = test::run_command(synth_cmd(300, run) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The complex of the first run is not replaced by a half-written one, nor are the later
  // stage files touched.
  std::map<std::string, std::string> before;
  for (const char* f : {"earlier.txt", "run/complex.h5", "run/filtration-0.h5", "run/cages-0.h5"})
    before[mnt + "/" + f] = test::read_file(mnt + "/" + f);
  expect_clean_enospc(synth_cmd(3000, run, 2) + " -q", "complex.h5", mnt, before);
  // The stage files changed, so the earlier summary is gone rather than wrong; the new
  // samples file is whole.
  EXPECT_FALSE(fs::exists(run + "/summary.json"));
  EXPECT_FALSE(fs::exists(run + "/cages.csv"));
  EXPECT_EQ(read_samples(run + "/samples.h5").params.seed, 2u);
}

// ---------------------------------------------------------------------------------------
// Output paths: exit 2 before any input is read (an input that does not exist would be exit
// 3, so exit 2 shows the output was checked first).

void expect_output_refused(const std::string& command, const std::string& message) {
  SCOPED_TRACE(command);
  const auto r = test::run_command(command);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos)
      << "expected '" << message << "' in: " << r.output;
}

TEST(OutputSafety, OutputPathsAreCheckedBeforeTheWork) {
  test::TempDir tmp;
  const std::string folder = tmp.file("folder"), file = tmp.file("file.txt");
  const std::string missing = q(tmp.file("missing.h5"));
  fs::create_directories(folder);
  test::write_file(file, "a file\n");
  const std::string refused = "is a folder; give the name of the file";
  expect_output_refused(bin("ebcs-sample") + " -p " + q(tmp.file("no-part.wkt")) + " -g " + jaw() +
                            " -n 100 -o " + q(folder),
                        refused);
  expect_output_refused(bin("ebcs-triangulate") + " " + missing + " -o " + q(folder), refused);
  expect_output_refused(bin("ebcs-filtration") + " " + missing + " -o " + q(folder), refused);
  expect_output_refused(
      bin("ebcs-persistence") + " " + missing + " " + missing + " -o " + q(folder), refused);
  expect_output_refused(
      bin("ebcs-triangulate") + " " + missing + " -o " + q(tmp.file("no-such-folder/c.h5")),
      "does not exist");
  expect_output_refused(bin("ebcs-triangulate") + " " + missing + " -o " + q(file + "/c.h5"),
                        "is not a folder");
  expect_output_refused(bin("ebcs-gripper") +
                            " parallel-jaw --jaw-width 4 --jaw-height 1 --opening 2 -o " +
                            q(folder),
                        refused);

  const std::string s =
      bin("ebcs-synthesize") + " -p " + q(tmp.file("no-part.wkt")) + " -g " + jaw() + " -n 100 -o ";
  expect_output_refused(s + q(file), "is a file, not a folder");
  expect_output_refused(s + q(file + "/run"), "is a file, so the folder cannot be made");
  const std::string run = tmp.file("run");
  fs::create_directories(run + "/complex.h5");
  expect_output_refused(s + q(run), "complex.h5' is a folder, where the run writes a file");
  fs::remove(run + "/complex.h5");
  fs::create_directories(run + "/summary.json");
  expect_output_refused(s + q(run), "summary.json' is a folder");
  EXPECT_EQ(temporaries(tmp.path()), std::vector<std::string>());

  // A folder that cannot be written: a read-only mount (root ignores permission bits).
  const std::string ro = tmp.file("ro");
  if (::geteuid() != 0) {
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  }
  Tmpfs ro_mount(ro, "ro,size=64k");
  if (::geteuid() == 0 && !ro_mount.mounted()) {
    std::printf("[skipped part] read-only folder: cannot mount a tmpfs here: %s\n",
                ro_mount.why().c_str());
    return;
  }
  expect_output_refused(bin("ebcs-triangulate") + " " + missing + " -o " + q(ro + "/c.h5"),
                        "cannot write in the folder");
  expect_output_refused(s + q(ro), "cannot write in the folder");
  expect_output_refused(s + q(ro + "/run"), "cannot write in the folder");
  if (::geteuid() != 0) fs::permissions(ro, fs::perms::owner_all);
}

// ---------------------------------------------------------------------------------------
// One writer per folder.

std::map<std::string, std::string> provenance_of(const std::string& path, const char* format,
                                                 int64_t version) {
  const h5::File f = h5::File::open(path, format, version);
  return read_provenance(f).parameters;
}

// summary.json agrees with the stage files beside it: the seed of samples.h5, and the content
// hash each file records (and the chain of hashes from file to file).
void expect_consistent_or_throw(const std::string& dir);
void expect_consistent(const std::string& dir) {
  SCOPED_TRACE(dir);
  try {
    expect_consistent_or_throw(dir);
  } catch (const std::exception& e) {  // a missing or unreadable file: say which
    std::string files;
    for (const auto& f : fs::directory_iterator(dir)) files += " " + f.path().filename().string();
    ADD_FAILURE() << "inconsistent folder: " << e.what() << "; files:" << files;
  }
}
void expect_consistent_or_throw(const std::string& dir) {
  const json s = json::parse(test::read_file(dir + "/summary.json"));
  EXPECT_EQ(s.at("parameters").at("seed").get<uint64_t>(),
            read_samples(dir + "/samples.h5").params.seed);
  const auto ps = provenance_of(dir + "/samples.h5", kSamplesFormat, kSamplesFormatVersion);
  const auto pc = provenance_of(dir + "/complex.h5", kComplexFormat, kComplexFormatVersion);
  const auto pf =
      provenance_of(dir + "/filtration-0.h5", kFiltrationFormat, kFiltrationFormatVersion);
  const auto pg = provenance_of(dir + "/cages-0.h5", kCagesFormat, kCagesFormatVersion);
  const json& f = s.at("stage_files");
  EXPECT_EQ(f.at("samples.h5").at("content_sha256"), ps.at("content_sha256"));
  EXPECT_EQ(f.at("complex.h5").at("content_sha256"), pc.at("complex_content_sha256"));
  EXPECT_EQ(f.at("filtration-0.h5").at("content_sha256"), pf.at("filtration_content_sha256"));
  EXPECT_EQ(f.at("cages-0.h5").at("content_sha256"), pg.at("cages_content_sha256"));
  EXPECT_EQ(pc.at("samples_content_sha256"), ps.at("content_sha256"));
  EXPECT_EQ(pf.at("complex_content_sha256"), pc.at("complex_content_sha256"));
  EXPECT_EQ(pg.at("filtration_content_sha256"), pf.at("filtration_content_sha256"));
}

// The test itself holds the folder's lock, as a run would, with its pid in the file.
class HeldLock {
 public:
  explicit HeldLock(const std::string& dir) {
    fs::create_directories(dir);
    fd_ = ::open((dir + "/.ebcs.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    EXPECT_GE(fd_, 0);
    EXPECT_EQ(::flock(fd_, LOCK_EX | LOCK_NB), 0);
    const std::string me = "pid " + std::to_string(::getpid()) + " on test (the test)\n";
    EXPECT_EQ(::ftruncate(fd_, 0), 0);
    EXPECT_EQ(::pwrite(fd_, me.data(), me.size(), 0), ssize_t(me.size()));
  }
  ~HeldLock() { release(); }
  void release() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

// Starts `command` in the background; its output goes to `log`, its exit code to `rc`.
void start(const std::string& command, const std::string& log, const std::string& rc) {
  fs::remove(rc);
  test::run_command("( " + command + " > " + q(log) + " 2>&1 < /dev/null; echo $? > " + q(rc) +
                    " ) > /dev/null 2>&1 &");
}
// Waits (up to a generous limit, so a broken build cannot hang the suite) until `pred`.
template <typename P>
bool eventually(P pred) {
  for (int i = 0; i < 1200; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return pred();
}
int exit_code_in(const std::string& rc) {
  const std::string t = test::read_file(rc);
  return t.empty() ? -1 : std::stoi(t);
}
bool has_text(const std::string& file, const std::string& text) {
  return test::read_file(file).find(text) != std::string::npos;
}

TEST(OutputSafety, ASecondRunRefusesOrWaitsForTheHolder) {
  test::TempDir tmp;
  const std::string run = tmp.file("run");
  HeldLock held(run);
  const std::string pid = "pid " + std::to_string(::getpid());
  auto r = test::run_command(synth_cmd(3000, run) + " --lock fail");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("another run is writing this folder (" + pid), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(run + "/samples.h5"));
  r = test::run_command(bin("ebcs-verify") + " " + q(run) + " --lock fail");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("another run is writing this folder (" + pid), std::string::npos)
      << r.output;

  // --lock wait (the default): it says whom it waits for, and runs once the lock is free.
  const std::string log = tmp.file("log"), rc = tmp.file("rc");
  start(synth_cmd(3000, run), log, rc);
  ASSERT_TRUE(eventually([&] { return has_text(log, "waiting for " + pid); }))
      << test::read_file(log);
  EXPECT_FALSE(fs::exists(rc)) << "it did not wait: " << test::read_file(log);
  EXPECT_FALSE(fs::exists(run + "/samples.h5"));
  held.release();
  ASSERT_TRUE(eventually([&] { return exit_code_in(rc) >= 0; })) << test::read_file(log);
  EXPECT_EQ(exit_code_in(rc), 0) << test::read_file(log);
  expect_consistent(run);
  // The lock file names the last holder.
  EXPECT_NE(test::read_file(run + "/.ebcs.lock").find("(ebcs-synthesize)"), std::string::npos);
}

TEST(OutputSafety, TwoRunsWithDifferentSeedsLeaveAConsistentFolder) {
  test::TempDir tmp;
  int waited = 0, refused = 0;
  for (int rep = 0; rep < 4; ++rep) {
    SCOPED_TRACE(rep);
    const std::string run = tmp.file("run" + std::to_string(rep));
    const std::string log1 = tmp.file("log1"), log2 = tmp.file("log2"), rc1 = tmp.file("rc1"),
                      rc2 = tmp.file("rc2");
    // The first repetition holds the lock while both start, so both certainly meet it;
    // the others race freely. The last one lets the second run refuse instead of waiting.
    auto held = rep == 0 ? std::make_unique<HeldLock>(run) : nullptr;
    const std::string second_lock = rep == 3 ? " --lock fail" : "";
    start(synth_cmd(3000, run, 1), log1, rc1);
    start(synth_cmd(3000, run, 2) + second_lock, log2, rc2);
    if (held) {
      ASSERT_TRUE(eventually([&] {
        return has_text(log1, "waiting for") && has_text(log2, "waiting for");
      })) << test::read_file(log1)
          << test::read_file(log2);
      held.reset();
    }
    ASSERT_TRUE(eventually([&] { return exit_code_in(rc1) >= 0 && exit_code_in(rc2) >= 0; }));
    const int c1 = exit_code_in(rc1), c2 = exit_code_in(rc2);
    EXPECT_EQ(c1, 0) << test::read_file(log1);
    if (rep == 3 && c2 == 1) {
      EXPECT_TRUE(has_text(log2, "another run is writing this folder (pid "))
          << test::read_file(log2);
      ++refused;
    } else {
      EXPECT_EQ(c2, 0) << test::read_file(log2);
    }
    waited += has_text(log1, "waiting for") + has_text(log2, "waiting for");
    expect_consistent(run);
    EXPECT_EQ(temporaries(run), std::vector<std::string>());
  }
  std::printf("[two writers] %d waits and %d refusals in 4 repetitions\n", waited, refused);
  EXPECT_GE(waited, 2);
}

// ---------------------------------------------------------------------------------------
// A rerun that changes the stage files removes the old summary first.

TEST(OutputSafety, ARerunFailingMidwayLeavesNoStaleSummary) {
  test::TempDir tmp;
  const std::string run = tmp.file("run");
  auto r = test::run_command(synth_cmd(3000, run) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_consistent(run);
  const std::string summary = test::read_file(run + "/summary.json");

  // The same parameters, failing after sampling: every file is reused, nothing changes, so
  // the summary stays.
  r = test::run_command("EBCS_TEST_FAIL_AFTER=samples " + synth_cmd(3000, run) + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("EBCS_TEST_FAIL_AFTER=samples"), std::string::npos) << r.output;
  EXPECT_EQ(test::read_file(run + "/summary.json"), summary);

  // New parameters with --force, failing after sampling (or after the complex): the new
  // samples are written, and the old summary and cages.csv are gone.
  for (const char* stage : {"samples", "complex"}) {
    SCOPED_TRACE(stage);
    r = test::run_command(synth_cmd(3000, run) + " -q");  // a summary to invalidate
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_TRUE(fs::exists(run + "/summary.json"));
    r = test::run_command(std::string("EBCS_TEST_FAIL_AFTER=") + stage + " " +
                          synth_cmd(3000, run, 2) + " -q --force");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(read_samples(run + "/samples.h5").params.seed, 2u);
    EXPECT_FALSE(fs::exists(run + "/summary.json"));
    EXPECT_FALSE(fs::exists(run + "/cages.csv"));
  }
  // The rerun without the failure finishes the folder, consistently.
  r = test::run_command(synth_cmd(3000, run, 2) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_consistent(run);
  EXPECT_TRUE(json::parse(test::read_file(run + "/summary.json")).at("reused").at("samples"));
}

}  // namespace
}  // namespace ebcs
