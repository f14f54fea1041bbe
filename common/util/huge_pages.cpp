#include "common/util/huge_pages.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#include <unistd.h>
#define EBCS_CAN_RELAUNCH 1
#endif

namespace ebcs {

std::string huge_page_tunables(const char* tunables, const char* opt_out,
                               const std::string& thp_modes) {
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  if (opt_out && std::strcmp(opt_out, "0") == 0) return "";
  if (tunables && std::strstr(tunables, kTunable)) return "";
  if (thp_modes.find("[madvise]") == std::string::npos) return "";
  const std::string value =
      std::string(kTunable) + "=1:glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736";
  return tunables && *tunables ? std::string(tunables) + ":" + value : value;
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
