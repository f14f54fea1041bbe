#include "common/util/huge_pages.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#include <unistd.h>
#define EBCS_CAN_RELAUNCH 1
#endif

namespace ebcs {
namespace {

// Whether the colon-separated list names `key` (as "key=...").
bool names(const char* tunables, const std::string& key) {
  if (!tunables) return false;
  const std::string list = std::string(":") + tunables;
  return list.find(":" + key + "=") != std::string::npos;
}

}  // namespace

std::string huge_page_tunables(const char* tunables, const char* opt_out,
                               const std::string& thp_modes) {
  if (opt_out && std::strcmp(opt_out, "0") == 0) return "";
  std::vector<std::string> wanted;
  if (thp_modes.find("[madvise]") != std::string::npos) wanted.push_back("glibc.malloc.hugetlb=1");
  wanted.push_back("glibc.malloc.mmap_max=0");
  wanted.push_back("glibc.malloc.trim_threshold=68719476736");
  wanted.push_back("glibc.malloc.arena_max=1");
  // Only the keys not named yet: the user's own values stay, and the relaunched process
  // (which has them all) does not relaunch again.
  std::string added;
  for (const std::string& w : wanted) {
    if (names(tunables, w.substr(0, w.find('=')))) continue;
    added += (added.empty() ? "" : ":") + w;
  }
  if (added.empty()) return "";
  return tunables && *tunables ? std::string(tunables) + ":" + added : added;
}

void relaunch_with_huge_pages(char** argv) {
#ifdef EBCS_CAN_RELAUNCH
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  std::string modes;
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::getline(thp, modes);
  const std::string value = huge_page_tunables(tunables, std::getenv("EBCS_HUGE_PAGES"), modes);
  if (value.empty()) return;
  const std::string previous = tunables ? tunables : "";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The relaunch failed: carry on as we are, and leave children the environment we found.
  if (tunables)
    setenv("GLIBC_TUNABLES", previous.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

}  // namespace ebcs
