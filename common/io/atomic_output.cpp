#include "common/io/atomic_output.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>

namespace ebcs {
namespace {

std::string errno_text() { return std::strerror(errno); }

// The folder and the file name of a path ("." for a bare name).
void split_path(const std::string& path, std::string& dir, std::string& name) {
  size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) {
    dir = ".";
    name = path;
  } else {
    dir = slash == 0 ? "/" : path.substr(0, slash);
    name = path.substr(slash + 1);
  }
}

std::string random_suffix() {
  std::random_device rd;
  uint64_t r = (uint64_t(rd()) << 32) ^ rd();
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(r));
  return buf;
}

void fsync_path(const std::string& path, int flags, const std::string& what) {
  int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(path + ": cannot open " + what + " to sync: " + errno_text());
  int rc = ::fsync(fd);
  int err = errno;
  ::close(fd);
  // Some filesystems cannot sync a folder (EINVAL); the rename itself has happened.
  if (rc != 0 && !(err == EINVAL && (flags & O_DIRECTORY)))
    throw std::runtime_error(path + ": cannot sync " + what + ": " + std::strerror(err));
}

// This machine's name as it appears in temporary names (no '/' or '.').
std::string host_tag() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0 || !buf[0]) return "host";
  std::string h(buf);
  for (char& c : h)
    if (c == '/' || c == '.') c = '_';
  return h;
}

// Removes ".<name>.tmp.<host>.<pid>.<16 hex>" files of this host whose process is gone (a
// writer killed before it could clean up). Files of other hosts (a shared folder on a
// cluster) and of live processes are left alone.
void remove_stale_temporaries(const std::string& dir, const std::string& name,
                              const std::string& host) {
  const std::string head = "." + name + ".tmp." + host + ".";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string f = e->d_name;
    if (f.size() <= head.size() || f.compare(0, head.size(), head) != 0) continue;
    const std::string rest = f.substr(head.size());  // "<pid>.<16 hex>"
    const size_t dot = rest.find('.');
    if (dot == std::string::npos || dot == 0 || rest.size() - dot - 1 != 16) continue;
    const std::string pid_text = rest.substr(0, dot), hex = rest.substr(dot + 1);
    if (pid_text.find_first_not_of("0123456789") != std::string::npos ||
        hex.find_first_not_of("0123456789abcdef") != std::string::npos || pid_text.size() > 9)
      continue;
    const pid_t pid = pid_t(std::stol(pid_text));
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    ::unlink(((dir == "/" ? "" : dir) + "/" + f).c_str());
  }
  ::closedir(d);
}

}  // namespace

bool is_atomic_output_temporary(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const std::string f = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t tmp = f.rfind(".tmp.");
  if (f.size() < 2 || f[0] != '.' || tmp == std::string::npos || tmp < 2) return false;
  // "<host>.<pid>.<16 hex>" after ".tmp."; the host tag has no dots (host_tag).
  const std::string rest = f.substr(tmp + 5);
  const size_t d1 = rest.find('.');
  if (d1 == std::string::npos || d1 == 0) return false;
  const std::string tail = rest.substr(d1 + 1);  // "<pid>.<16 hex>"
  const size_t d2 = tail.find('.');
  if (d2 == std::string::npos || d2 == 0 || tail.size() - d2 - 1 != 16) return false;
  const std::string pid = tail.substr(0, d2), hex = tail.substr(d2 + 1);
  return pid.find_first_not_of("0123456789") == std::string::npos &&
         hex.find_first_not_of("0123456789abcdef") == std::string::npos;
}

AtomicOutput::AtomicOutput(std::string final_path) : final_(std::move(final_path)) {
  std::string dir, name;
  split_path(final_, dir, name);
  if (name.empty() || name == "." || name == "..")
    throw std::invalid_argument("output path '" + final_ + "' does not name a file");
  struct stat st {};
  if (::stat(final_.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw std::runtime_error(final_ + ": is a folder; cannot write an output there");
  const std::string host = host_tag();
  remove_stale_temporaries(dir, name, host);
  std::string prefix = (dir == "/" ? "/" : dir + "/") + "." + name + ".tmp." + host + "." +
                       std::to_string(::getpid()) + ".";
  // Reserve a fresh name (O_EXCL), which also checks early that the folder is writable.
  for (int attempt = 0;; ++attempt) {
    temp_ = prefix + random_suffix();
    int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      break;
    }
    if (errno != EEXIST || attempt >= 16) {
      std::string err = errno_text();
      temp_.clear();
      throw std::runtime_error(final_ + ": cannot create a temporary file in '" + dir +
                               "': " + err);
    }
  }
}

AtomicOutput::~AtomicOutput() {
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicOutput::commit() {
  if (committed_) throw std::logic_error(final_ + ": output committed twice");
  fsync_path(temp_, O_RDONLY, "the temporary file");
  if (::rename(temp_.c_str(), final_.c_str()) != 0)
    throw std::runtime_error(final_ + ": cannot rename the temporary file '" + temp_ +
                             "' over it: " + errno_text());
  committed_ = true;
  std::string dir, name;
  split_path(final_, dir, name);
  fsync_path(dir, O_RDONLY | O_DIRECTORY, "the folder");
}

void write_text_atomically(const std::string& path, const std::string& text) {
  AtomicOutput out(path);
  int fd = ::open(out.temp_path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(out.temp_path() + ": cannot open: " + errno_text());
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      std::string err = errno_text();
      ::close(fd);
      throw std::runtime_error(path + ": cannot write: " + err);
    }
    done += size_t(n);
  }
  if (::close(fd) != 0) throw std::runtime_error(path + ": cannot write: " + errno_text());
  out.commit();
}

}  // namespace ebcs
