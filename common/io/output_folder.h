#pragma once
// Checks of output paths before any work starts, the one-writer-per-folder lock of a run
// folder, and the removal of a run folder's summary before its stage files change
// (docs/cli.md "Output paths and run folders").
#include <string>
#include <vector>

namespace ebcs {

// Refuses, with UsageError (exit code 2) naming `option`, an output file path that cannot be
// written: one that names a folder (or ends in '/'), whose folder does not exist or is not a
// folder, or whose folder is not writable (checked by creating and removing a temporary file
// there, so read-only mounts and ACLs count, and root is not fooled by permission bits).
// Nothing is left behind. Call it before the work that produces the file.
void check_output_file(const std::string& option, const std::string& path);

// The same for an output folder `dir`: it must be a folder, or not exist yet with its nearest
// existing ancestor a writable folder (the run creates the missing ones); an existing `dir`
// must be writable, and none of `names` (files the run writes there) may be a folder.
void check_output_folder(const std::string& option, const std::string& dir,
                         const std::vector<std::string>& names);

// How a second writer of a locked folder behaves.
enum class LockMode { kWait, kFail };
// "wait" or "fail"; anything else is a UsageError.
LockMode parse_lock_mode(const std::string& text);

// An exclusive advisory lock (flock(2)) on `<dir>/.ebcs.lock`, held for the object's lifetime.
// The holder writes its pid (and host) into the file. When another process holds it, kWait
// blocks until it is released (saying so on stderr unless `quiet`), kFail throws
// std::runtime_error (exit code 1) naming the folder and the holder's pid. The kernel drops
// the lock when the holder exits or is killed, so a crashed run never leaves the folder locked;
// the file itself stays (removing it would let two writers lock two different files).
class FolderLock {
 public:
  static constexpr const char* kFileName = ".ebcs.lock";
  FolderLock(const std::string& dir, LockMode mode, bool quiet, const std::string& tool);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// The files of a run folder that describe its stage files as a whole (summary.json,
// cages.csv, the verification and the report): removed, summary.json first, and the removal
// made durable (folder fsync) before a run changes any stage file, so that a run killed or
// failing midway never leaves a summary that disagrees with the stage files beside it.
// Returns the names removed.
std::vector<std::string> remove_run_summary(const std::string& dir);

}  // namespace ebcs
