#include "common/io/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

#include "common/io/provenance.h"
#include "common/util/errors.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Whether a file can be created in the existing folder `dir` ("" if so, else the reason):
// creating one is the only test that sees read-only mounts, ACLs and quotas alike, and is not
// fooled by permission bits when running as root. The file is removed at once.
std::string probe_writable(const std::string& dir) {
  const std::string probe = (dir == "/" ? "" : dir) + "/.ebcs-write-check." +
                            std::to_string(::getpid()) + "." + host_name();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return errno == EEXIST ? "" : std::strerror(errno);
  ::close(fd);
  ::unlink(probe.c_str());
  return "";
}

// stat(2) that says what is there: 'd' a folder, 'f' anything else, 0 nothing (or an error
// in `err`).
char kind_of(const std::string& path, int& err) {
  struct stat st {};
  err = 0;
  if (::stat(path.c_str(), &st) == 0) return S_ISDIR(st.st_mode) ? 'd' : 'f';
  err = errno;
  return 0;
}

void check_folder_writable(const std::string& option, const std::string& given,
                           const std::string& dir) {
  const std::string why = probe_writable(dir);
  if (!why.empty())
    throw UsageError(option + " " + quoted(given) + ": cannot write in the folder " + quoted(dir) +
                     " (" + why + ")");
}

}  // namespace

void check_output_file(const std::string& option, const std::string& path) {
  if (path.empty()) throw UsageError(option + " is empty");
  int err = 0;
  if (path.back() == '/' || kind_of(path, err) == 'd')
    throw UsageError(option + " " + quoted(path) + " is a folder; give the name of the file");
  const fs::path parent = fs::path(path).parent_path();
  const std::string dir = parent.empty() ? "." : parent.string();
  const char k = kind_of(dir, err);
  if (k == 0)
    throw UsageError(option + " " + quoted(path) + ": its folder " + quoted(dir) +
                     " does not exist (" + std::strerror(err) + ")");
  if (k != 'd')
    throw UsageError(option + " " + quoted(path) + ": " + quoted(dir) + " is not a folder");
  check_folder_writable(option, path, dir);
}

void check_output_folder(const std::string& option, const std::string& dir,
                         const std::vector<std::string>& names) {
  if (dir.empty()) throw UsageError(option + " is empty");
  int err = 0;
  const char k = kind_of(dir, err);
  if (k == 'f')
    throw UsageError(option + " " + quoted(dir) +
                     " is a file, not a folder; give a folder for the run's files");
  if (k == 'd') {
    check_folder_writable(option, dir, dir);
    for (const std::string& n : names) {
      const std::string p = dir + "/" + n;
      if (kind_of(p, err) == 'd')
        throw UsageError(option + " " + quoted(dir) + ": " + quoted(p) +
                         " is a folder, where the run writes a file");
    }
    return;
  }
  if (err != ENOENT && err != ENOTDIR)
    throw UsageError(option + " " + quoted(dir) + ": " + std::strerror(err));
  // Not there yet: the nearest existing ancestor must be a folder the run can write in.
  fs::path p = fs::absolute(fs::path(dir)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "a/b/" -> "a/b"
  while (p != p.root_path()) {
    p = p.parent_path();
    const char a = kind_of(p.string(), err);
    if (a == 'd') break;
    if (a == 'f')
      throw UsageError(option + " " + quoted(dir) + ": " + quoted(p.string()) +
                       " is a file, so the folder cannot be made");
    if (err != ENOENT && err != ENOTDIR)
      throw UsageError(option + " " + quoted(dir) + ": " + std::strerror(err));
  }
  check_folder_writable(option, dir, p.string());
}

LockMode parse_lock_mode(const std::string& text) {
  if (text == "wait") return LockMode::kWait;
  if (text == "fail") return LockMode::kFail;
  throw UsageError("--lock must be wait or fail, got '" + text + "'");
}

namespace {

// What the holder wrote into the lock file ("pid 1234 on host (tool)"), or "" if nothing.
std::string holder_text(int fd) {
  char buf[256] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, size_t(n)) : "";
  s = s.substr(0, s.find('\n'));
  return s;
}

// The current holder, as it wrote itself into the lock file. A holder writes its line just
// after it got the lock, so for a moment the file can be empty (a new folder) or still name
// the previous holder, whose process is gone: read again for up to about a second.
std::string current_holder(int fd) {
  const std::string here = " on " + host_name() + " ";
  std::string s;
  for (int attempt = 0; attempt < 20; ++attempt) {
    s = holder_text(fd);
    bool stale = s.empty();
    if (!stale && s.rfind("pid ", 0) == 0 && s.find(here) != std::string::npos) {
      const long pid = std::strtol(s.c_str() + 4, nullptr, 10);
      stale = pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH;
    }
    if (!stale) break;
    ::usleep(50000);
  }
  return s;
}

// The lock files this process holds (device, inode), so that a second lock of the same folder
// in one process fails instead of waiting for itself.
std::mutex held_mutex;
std::set<std::pair<dev_t, ino_t>> held_files;

std::pair<dev_t, ino_t> file_id(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return {0, 0};
  return {st.st_dev, st.st_ino};
}
bool held_here(int fd) {
  std::lock_guard<std::mutex> lock(held_mutex);
  return held_files.count(file_id(fd)) > 0;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, LockMode mode, bool quiet, const std::string& tool)
    : path_((dir == "/" ? "" : dir) + "/" + kFileName) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0)
    throw std::runtime_error(path_ +
                             ": cannot open the folder's lock file: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err != EWOULDBLOCK) {
      ::close(fd_);
      throw std::runtime_error(path_ + ": cannot lock: " + std::strerror(err));
    }
    std::string holder = current_holder(fd_);
    if (holder.empty()) holder = "a process that has not yet written its pid";
    if (mode == LockMode::kFail) {
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error(dir + ": another run is writing this folder (" + holder + ", lock " +
                               path_ + "); wait for it to finish, or pass --lock wait");
    }
    // Waiting for a lock this very process holds would never end.
    if (held_here(fd_)) {
      ::close(fd_);
      fd_ = -1;
      throw std::logic_error(path_ + ": this process already holds the folder's lock");
    }
    if (!quiet)
      std::cerr << tool << ": waiting for " << holder << ", which is writing " << dir << " (lock "
                << path_ << ")" << std::endl;
    int rc;
    while ((rc = ::flock(fd_, LOCK_EX)) != 0 && errno == EINTR) {}
    if (rc != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error(path_ + ": cannot lock: " + why);
    }
  }
  {
    std::lock_guard<std::mutex> lock(held_mutex);
    held_files.insert(file_id(fd_));
  }
  // The holder's name, for the refusal message of the next writer. A failure here loses
  // only that message, not the lock.
  const std::string me =
      "pid " + std::to_string(::getpid()) + " on " + host_name() + " (" + tool + ")\n";
  // Written over the old line, then cut to length, so the file is never empty meanwhile.
  if (::pwrite(fd_, me.data(), me.size(), 0) == ssize_t(me.size())) {
    const int rc = ::ftruncate(fd_, off_t(me.size()));
    (void)rc;
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  {
    std::lock_guard<std::mutex> lock(held_mutex);
    held_files.erase(file_id(fd_));
  }
  ::close(fd_);  // releases the lock
}

std::vector<std::string> remove_run_summary(const std::string& dir) {
  std::vector<std::string> removed;
  for (const char* name :
       {"summary.json", "cages.csv", "verify.json", "verify.h5", "report.html"}) {
    const std::string p = dir + "/" + name;
    if (::unlink(p.c_str()) == 0) {
      removed.push_back(name);
    } else if (errno != ENOENT) {
      throw std::runtime_error(
          p + ": cannot remove the summary of the earlier run: " + std::strerror(errno));
    }
  }
  if (!removed.empty()) {
    // The removal must reach the disk before any stage file is replaced.
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
  return removed;
}

}  // namespace ebcs
