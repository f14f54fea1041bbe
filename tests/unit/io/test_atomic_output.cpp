#include "common/io/atomic_output.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "common/io/hdf5_file.h"
#include "common/util/errors.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;
using test::file_exists;
using test::read_file;
using test::TempDir;
using test::write_file;

std::vector<std::string> folder_entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicOutput, TempIsHiddenInTheSameFolderAndUnique) {
  TempDir dir;
  std::string final_path = dir.file("out.h5");
  AtomicOutput a(final_path), b(final_path);
  EXPECT_EQ(a.final_path(), final_path);
  const std::string head = dir.path() + "/.out.h5.tmp.";
  const std::string tail = "." + std::to_string(getpid()) + ".";
  EXPECT_EQ(a.temp_path().rfind(head, 0), 0u) << a.temp_path();
  const std::string prefix = a.temp_path().substr(0, a.temp_path().find(tail) + tail.size());
  EXPECT_NE(a.temp_path().find(tail), std::string::npos) << a.temp_path();  // <host>.<pid>.
  EXPECT_GT(a.temp_path().size(), prefix.size());
  EXPECT_NE(a.temp_path(), b.temp_path());
  EXPECT_TRUE(file_exists(a.temp_path()));  // reserved at construction
  EXPECT_FALSE(file_exists(final_path));
}

TEST(AtomicOutput, CommitReplacesTheFinalFileOnlyOnCommit) {
  TempDir dir;
  std::string final_path = dir.file("summary.json");
  write_file(final_path, "old");
  std::string temp;
  {
    AtomicOutput out(final_path);
    temp = out.temp_path();
    write_file(temp, "new content");
    EXPECT_EQ(read_file(final_path), "old");
    out.commit();
    EXPECT_EQ(read_file(final_path), "new content");
    EXPECT_FALSE(file_exists(temp));
    EXPECT_THROW(out.commit(), std::logic_error);
  }
  EXPECT_EQ(read_file(final_path), "new content");  // the destructor leaves it alone
  EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"summary.json"});
}

TEST(AtomicOutput, UncommittedTempIsRemovedAndOldFileSurvives) {
  TempDir dir;
  std::string fresh = dir.file("fresh.h5"), existing = dir.file("existing.h5");
  write_file(existing, "previous run");
  std::string t1, t2;
  {
    AtomicOutput a(fresh);
    t1 = a.temp_path();
    write_file(t1, "partial");
  }
  EXPECT_FALSE(file_exists(t1));
  EXPECT_FALSE(file_exists(fresh));
  // A write abandoned by an exception.
  try {
    AtomicOutput b(existing);
    t2 = b.temp_path();
    write_file(t2, "half of the new");
    throw std::runtime_error("stage failed");
  } catch (const std::runtime_error&) {}
  EXPECT_FALSE(file_exists(t2));
  EXPECT_EQ(read_file(existing), "previous run");
  EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"existing.h5"});
}

TEST(AtomicOutput, WriteTextAtomically) {
  TempDir dir;
  std::string path = dir.file("cages.csv");
  write_text_atomically(path, "a,b\n1,2\n");
  EXPECT_EQ(read_file(path), "a,b\n1,2\n");
  std::string big(3 << 20, 'x');
  write_text_atomically(path, big);
  EXPECT_EQ(read_file(path), big);
  write_text_atomically(path, "");
  EXPECT_EQ(read_file(path), "");
  EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"cages.csv"});
}

TEST(AtomicOutput, BadDestinationsThrow) {
  TempDir dir;
  EXPECT_THROW(AtomicOutput(dir.file("no/such/folder/x.csv")), std::runtime_error);
  EXPECT_THROW(write_text_atomically(dir.file("missing/x.csv"), "x"), std::runtime_error);
  EXPECT_THROW(AtomicOutput(dir.path()), std::runtime_error);  // a folder
  EXPECT_THROW(AtomicOutput(dir.path() + "/"), std::invalid_argument);
  EXPECT_THROW(AtomicOutput(""), std::invalid_argument);
}

TEST(AtomicOutput, Hdf5FileThroughAtomicOutput) {
  TempDir dir;
  std::string path = dir.file("samples.h5");
  write_file(path, "old");
  {
    AtomicOutput out(path);
    h5::File f = h5::File::create(out.temp_path());
    f.set_format("ebcs-test", 1);
    f.write("v", std::vector<double>{1, 2, 3});
    f.mark_complete();
    f.close();
    EXPECT_EQ(read_file(path), "old");
    out.commit();
  }
  h5::File f = h5::File::open(path, "ebcs-test", 1);
  EXPECT_EQ(f.read_double("v"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"samples.h5"});
}

TEST(AtomicOutput, ACompleteButUnpublishedTemporaryIsRefused) {
  // What a writer killed between mark_complete and the rename leaves: a whole file under the
  // temporary name. It was never published, so File::open refuses it by its name.
  TempDir dir;
  AtomicOutput out(dir.file("cages.h5"));
  const std::string temp = out.temp_path();
  {
    h5::File f = h5::File::create(temp);
    f.set_format("ebcs-test", 1);
    f.mark_complete();
    f.close();
  }
  EXPECT_TRUE(is_atomic_output_temporary(temp));
  try {
    h5::File::open(temp, "ebcs-test", 1);
    FAIL() << "a temporary file was opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("temporary file of an interrupted writer"),
              std::string::npos)
        << e.what();
  }
  for (const char* name :
       {"cages.h5", "/a/b/.cages.h5", ".cages.h5.tmp.host.12.0123456789abcde",
        ".cages.h5.tmp.host.x1.0123456789abcdef", "cages.h5.tmp.h.1.0123456789abcdef",
        ".cages.h5.tmp.host.12.0123456789ABCDEF"})
    EXPECT_FALSE(is_atomic_output_temporary(name)) << name;
  EXPECT_TRUE(is_atomic_output_temporary("/x/.samples.h5.tmp.vm.4242.00ff00ff00ff00ff"));
}

// A child writes a large HDF5 file through AtomicOutput and is killed with SIGKILL mid-write:
// the final path keeps its old content (or stays absent), and the orphaned temporary file is
// refused by File::open.
void kill_writer_mid_write(const std::string& final_path) {
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(ready[0]);
    try {
      AtomicOutput out(final_path);
      h5::File f = h5::File::create(out.temp_path());
      f.set_format("ebcs-test", 1);
      std::vector<double> block(1 << 18, 1.5);  // 2 MiB
      for (int i = 0; i < 512; ++i) {           // 1 GiB, far more than is written before the kill
        f.write("d" + std::to_string(i), block);
        if (i == 0 && write(ready[1], "r", 1) != 1) _exit(3);
      }
      f.mark_complete();
      f.close();
      out.commit();
    } catch (...) {
      _exit(2);
    }
    _exit(0);
  }
  close(ready[1]);
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1) << "the writer did not start";
  close(ready[0]);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the writer finished before it was killed";
}

std::vector<std::string> orphans(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& name : folder_entries(dir))
    if (name.find(".tmp.") != std::string::npos) out.push_back(dir + "/" + name);
  return out;
}

TEST(AtomicOutput, SigkillMidWriteLeavesNoFinalFile) {
  TempDir dir;
  std::string path = dir.file("complex.h5");
  kill_writer_mid_write(path);
  EXPECT_FALSE(file_exists(path));
  std::vector<std::string> left = orphans(dir.path());
  ASSERT_EQ(left.size(), 1u);  // SIGKILL gives no chance to clean up
  EXPECT_THROW(h5::File::open(left[0], "ebcs-test", 1), InputError);
}

TEST(AtomicOutput, SigkillMidWriteKeepsTheOldFile) {
  TempDir dir;
  std::string path = dir.file("complex.h5");
  {
    AtomicOutput out(path);
    h5::File f = h5::File::create(out.temp_path());
    f.set_format("ebcs-test", 1);
    f.write("old", std::vector<int32_t>{7, 8, 9});
    f.mark_complete();
    f.close();
    out.commit();
  }
  std::string before = read_file(path);
  kill_writer_mid_write(path);
  EXPECT_EQ(read_file(path), before);
  h5::File f = h5::File::open(path, "ebcs-test", 1);
  EXPECT_EQ(f.read_int32("old"), (std::vector<int32_t>{7, 8, 9}));
  std::vector<std::string> left = orphans(dir.path());
  ASSERT_EQ(left.size(), 1u);
  EXPECT_THROW(h5::File::open(left[0], "ebcs-test", 1), InputError);
}

// The next output to the same path removes what a killed writer of this host left, but not
// temporaries of live processes, of other hosts, of other outputs, or other files.
TEST(AtomicOutput, NextWriteRemovesTemporariesOfKilledWriters) {
  TempDir dir;
  const std::string path = dir.file("complex.h5");
  kill_writer_mid_write(path);
  ASSERT_EQ(orphans(dir.path()).size(), 1u);
  const std::string killed = orphans(dir.path())[0];
  std::string live;
  {
    AtomicOutput other(path);  // a live writer (this process) of the same output
    live = other.temp_path();
  }
  // The killed writer's temporary is gone once a new output is opened.
  EXPECT_FALSE(file_exists(killed));
  // Lookalikes that must survive: another host, another output, a non-matching suffix.
  const std::string host_part = killed.substr(killed.find(".tmp.") + 5);
  const std::string pid_and_rand = host_part.substr(host_part.find('.') + 1);
  const std::string other_host = dir.path() + "/.complex.h5.tmp.elsewhere." + pid_and_rand;
  const std::string other_output = dir.path() + "/.samples.h5.tmp." + host_part;
  const std::string odd = killed + "x";
  for (const std::string& f : {other_host, other_output, odd}) write_file(f, "keep");
  { AtomicOutput again(path); }
  for (const std::string& f : {other_host, other_output, odd}) EXPECT_TRUE(file_exists(f)) << f;
  // A temporary of a live process (this one, via a second writer) is never touched.
  AtomicOutput held(path);
  { AtomicOutput another(path); }
  EXPECT_TRUE(file_exists(held.temp_path()));
}

}  // namespace
}  // namespace ebcs
