#include "common/util/resources.h"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "common/util/errors.h"
#include "common/util/progress.h"

namespace ebcs {
namespace {

// The first word of a file, or "".
std::string first_words(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// This process's cgroup folders for `controller` ("" for the v2 unified hierarchy), the
// nested one first (/sys/fs/cgroup/memory/<path>), then the mount's root, which is what a
// container sees as its own cgroup.
std::vector<std::string> cgroup_dirs(const std::string& controller) {
  std::vector<std::string> dirs;
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  const std::string base = controller.empty() ? "/sys/fs/cgroup" : "/sys/fs/cgroup/" + controller;
  while (std::getline(in, line)) {
    // "hierarchy-id:controller-list:path"
    const size_t a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string list = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
    bool match = controller.empty() ? list.empty() : false;
    std::stringstream names(list);
    std::string name;
    while (!controller.empty() && std::getline(names, name, ','))
      match = match || name == controller;
    if (match && path != "/") dirs.push_back(base + path);
  }
  dirs.push_back(base);
  return dirs;
}

// A cgroup number: std::nullopt for "max", -1, a missing file or "no limit" (v1 writes
// 2^63 rounded down to a page).
std::optional<uint64_t> cgroup_number(const std::string& path) {
  const std::string w = first_words(path);
  if (w.empty() || w == "max" || w[0] == '-') return std::nullopt;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(w.c_str(), &end, 10);
  if (end == w.c_str() || v >= (1ull << 60)) return std::nullopt;
  return uint64_t(v);
}

unsigned cgroup_cpu_limit() {
  for (const std::string& d : cgroup_dirs("")) {  // v2: "quota period" or "max period"
    std::istringstream in(first_words(d + "/cpu.max"));
    std::string quota;
    double period = 0;
    if (in >> quota >> period && quota != "max" && period > 0)
      return unsigned(std::max(1.0, std::ceil(std::atof(quota.c_str()) / period)));
  }
  for (const std::string& d : cgroup_dirs("cpu")) {
    const auto quota = cgroup_number(d + "/cpu.cfs_quota_us");
    const auto period = cgroup_number(d + "/cpu.cfs_period_us");
    if (quota && period && *period > 0)
      return unsigned(std::max<uint64_t>(1, (*quota + *period - 1) / *period));
  }
  return 0;  // no limit
}

std::optional<uint64_t> cgroup_memory_left() {
  std::optional<uint64_t> left;
  auto consider = [&](std::optional<uint64_t> limit, std::optional<uint64_t> usage) {
    if (!limit) return false;
    const uint64_t l = usage && *usage < *limit ? *limit - *usage : (usage ? 0 : *limit);
    left = left ? std::min(*left, l) : l;
    return true;
  };
  for (const std::string& d : cgroup_dirs(""))
    if (consider(cgroup_number(d + "/memory.max"), cgroup_number(d + "/memory.current"))) break;
  for (const std::string& d : cgroup_dirs("memory"))
    if (consider(cgroup_number(d + "/memory.limit_in_bytes"),
                 cgroup_number(d + "/memory.usage_in_bytes")))
      break;
  return left;
}

}  // namespace

unsigned available_cores() {
  unsigned n = std::max(1u, std::thread::hardware_concurrency());
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
    n = std::min(n, unsigned(CPU_COUNT(&set)));
  const unsigned quota = cgroup_cpu_limit();
  if (quota > 0) n = std::min(n, quota);
  return std::max(1u, n);
}

std::optional<uint64_t> available_memory_bytes() {
  if (const char* fake = std::getenv("EBCS_TEST_MEM_AVAILABLE_MB")) {
    char* end = nullptr;
    const double mb = std::strtod(fake, &end);
    if (end != fake && mb >= 0) return uint64_t(mb * 1024 * 1024);
  }
  std::optional<uint64_t> avail;
  std::ifstream in("/proc/meminfo");
  std::string key;
  uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb) {
    std::getline(in, unit);
    if (key == "MemAvailable:") {
      avail = kb * 1024;
      break;
    }
  }
  const std::optional<uint64_t> cg = cgroup_memory_left();
  if (cg) avail = avail ? std::min(*avail, *cg) : *cg;
  return avail;
}

std::string format_bytes(uint64_t bytes) {
  char buf[32];
  const double b = double(bytes);
  if (b >= 1024.0 * 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f GiB", b / (1024.0 * 1024 * 1024));
  else
    std::snprintf(buf, sizeof buf, "%.0f MiB", b / (1024.0 * 1024));
  return buf;
}

void check_memory(uint64_t need, const std::string& option, int64_t value, bool force,
                  bool quiet) {
  const std::optional<uint64_t> avail = available_memory_bytes();
  // A large run says what it expects to take, so a tight fit is no surprise either.
  constexpr uint64_t kTellAbove = uint64_t(1) << 30;
  if (need > kTellAbove && (!avail || need <= *avail))
    note(quiet, "memory: about " + format_bytes(need) + " at peak (estimated) for " + option + " " +
                    std::to_string(value) +
                    (avail ? ", of the " + format_bytes(*avail) + " available" : std::string()));
  if (!avail || need <= *avail) return;
  const std::string what = option + " " + std::to_string(value) + " needs about " +
                           format_bytes(need) + " of memory at peak (estimated), more than the " +
                           format_bytes(*avail) + " available";
  if (!force) throw UsageError(what + "; lower " + option + ", or give --force to run anyway");
  warn(quiet, what + "; going on (--force)");
}

}  // namespace ebcs
