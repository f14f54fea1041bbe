#include "common/util/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/util/errors.h"

namespace ebcs {
namespace {

// What is wrong with a file of this type as an input, or "" for a regular file.
std::string type_problem(mode_t mode, const std::string& kind) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) {
    const bool vowel = !kind.empty() && std::strchr("aeiouAEIOU", kind[0]);
    return std::string("is a directory, not ") + (vowel ? "an " : "a ") + kind;
  }
  const char* what = S_ISFIFO(mode)   ? "a FIFO"
                     : S_ISCHR(mode)  ? "a character device"
                     : S_ISBLK(mode)  ? "a block device"
                     : S_ISSOCK(mode) ? "a socket"
                                      : "not a file";
  return std::string("is not a regular file (") + what + ")";
}

}  // namespace

void check_input_file(const std::string& path, const std::string& kind) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path + ": cannot open: " + std::strerror(errno));
  const std::string problem = type_problem(st.st_mode, kind);
  if (!problem.empty()) throw InputError(path + ": " + problem);
}

std::string read_input_file(const std::string& path, const std::string& kind) {
  check_input_file(path, kind);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path + ": cannot read: " + std::strerror(errno));
  const std::string problem = type_problem(st.st_mode, kind);
  if (!problem.empty()) throw InputError(path + ": " + problem);
  std::string text;
  if (st.st_size > 0) text.reserve(size_t(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": read error: " + std::strerror(errno));
    }
    text.append(buf, size_t(n));
  }
  return text;
}

bool strip_utf8_bom(std::string& text) {
  if (text.compare(0, 3, kUtf8Bom) != 0) return false;
  text.erase(0, 3);
  return true;
}

}  // namespace ebcs
