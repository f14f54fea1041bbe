// common/io/output_folder.h: output paths refused before the work, the folder lock, and the
// removal of a run's summary.
#include "common/io/output_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/util/errors.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

std::string usage_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no UsageError)";
}

TEST(OutputFolder, OutputFilesThatCannotBeWrittenAreUsageErrors) {
  test::TempDir dir;
  const std::string file = dir.file("a.txt");
  test::write_file(file, "x");
  EXPECT_NO_THROW(check_output_file("--output", dir.file("new.h5")));
  EXPECT_NO_THROW(check_output_file("--output", file));  // replaced atomically
  EXPECT_NE(usage_message([&] {
              check_output_file("--output", dir.path());
            }).find("is a folder; give the name of the file"),
            std::string::npos);
  EXPECT_NE(usage_message([&] { check_output_file("--output", dir.file("x/")); }).find("folder"),
            std::string::npos);
  EXPECT_NE(usage_message([&] {
              check_output_file("-o", dir.file("no/x.h5"));
            }).find("-o '" + dir.file("no/x.h5") + "': its folder"),
            std::string::npos);
  EXPECT_NE(usage_message([&] { check_output_file("-o", file + "/x.h5"); }).find("is not a folder"),
            std::string::npos);
  // The writability probe leaves nothing behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(OutputFolder, OutputFoldersThatCannotBeWrittenAreUsageErrors) {
  test::TempDir dir;
  const std::string file = dir.file("a.txt");
  test::write_file(file, "x");
  EXPECT_NO_THROW(check_output_folder("--out", dir.file("new/deeper"), {}));
  EXPECT_NO_THROW(check_output_folder("--out", dir.path(), {"a.txt"}));
  EXPECT_NE(usage_message([&] {
              check_output_folder("--out", file, {});
            }).find("is a file, not a folder"),
            std::string::npos);
  EXPECT_NE(usage_message([&] {
              check_output_folder("--out", file + "/run", {});
            }).find("is a file, so the folder cannot be made"),
            std::string::npos);
  fs::create_directories(dir.file("sub"));
  EXPECT_NE(usage_message([&] {
              check_output_folder("--out", dir.path(), {"sub"});
            }).find("sub' is a folder, where the run writes a file"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir.file("new")));  // checked, not made
}

TEST(OutputFolder, LockRefusesASecondHolderNamingTheFirst) {
  test::TempDir dir;
  {
    FolderLock first(dir.path(), LockMode::kFail, true, "ebcs-test");
    EXPECT_NE(test::read_file(first.path()).find("pid " + std::to_string(::getpid()) + " on "),
              std::string::npos);
    // flock locks belong to an open file, so a second lock in this process conflicts too.
    try {
      FolderLock second(dir.path(), LockMode::kFail, true, "ebcs-test");
      ADD_FAILURE() << "a second lock was granted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("another run is writing this folder (pid " +
                                           std::to_string(::getpid())),
                std::string::npos)
          << e.what();
    }
  }
  {
    // Waiting for a lock this process holds would never end: refused instead.
    FolderLock first(dir.path(), LockMode::kWait, true, "ebcs-test");
    EXPECT_THROW(FolderLock(dir.path(), LockMode::kWait, true, "ebcs-test"), std::logic_error);
  }
  // Released with its holder.
  EXPECT_NO_THROW(FolderLock(dir.path(), LockMode::kFail, true, "ebcs-test"));
  EXPECT_EQ(parse_lock_mode("wait"), LockMode::kWait);
  EXPECT_EQ(parse_lock_mode("fail"), LockMode::kFail);
  EXPECT_THROW(parse_lock_mode("never"), UsageError);
}

TEST(OutputFolder, RemoveRunSummaryRemovesOnlyTheSummaryFiles) {
  test::TempDir dir;
  for (const char* f : {"summary.json", "cages.csv", "verify.json", "samples.h5", "notes.txt"})
    test::write_file(dir.file(f), "x");
  const auto removed = remove_run_summary(dir.path());
  EXPECT_EQ(removed, (std::vector<std::string>{"summary.json", "cages.csv", "verify.json"}));
  EXPECT_TRUE(fs::exists(dir.file("samples.h5")));
  EXPECT_TRUE(fs::exists(dir.file("notes.txt")));
  EXPECT_TRUE(remove_run_summary(dir.path()).empty());
}

}  // namespace
}  // namespace ebcs
