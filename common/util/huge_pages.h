#pragma once
// Transparent huge pages for the heap (glibc on Linux).
//
// Why: the stages allocate a few hundred MB in large arrays and CGAL containers, and on the
// virtualised machines this tool runs on, the kernel's first-touch fault for every 4 KiB page
// is a large share of the run: for the triangulation of 200k samples, about 120k faults and a
// quarter of the stage's time (measured with perf). glibc >= 2.35 can ask for transparent huge
// pages on its heap (the tunable glibc.malloc.hugetlb=1), which cuts the faults about tenfold,
// but tunables are read only at process start. So the executables relaunch themselves once,
// early, with the tunable added to GLIBC_TUNABLES. Results do not depend on it.
//
// Nothing happens when: EBCS_HUGE_PAGES=0 is set; GLIBC_TUNABLES already names the tunable
// (the relaunched process, or a user's own choice); the kernel does not offer huge pages on
// request ("[madvise]" in /sys/kernel/mm/transparent_hugepage/enabled: with "[always]" they are
// used anyway, with "[never]" not at all); the build has AddressSanitizer (its own allocator);
// or the platform is not glibc. If the relaunch fails, the process simply goes on.

#include <string>

namespace ebcs {

// The decision, separate for testing: the GLIBC_TUNABLES value to relaunch with, or "" for no
// relaunch. tunables and opt_out are the current GLIBC_TUNABLES and EBCS_HUGE_PAGES (null if
// unset); thp_modes is the line of /sys/kernel/mm/transparent_hugepage/enabled ("" if unknown).
std::string huge_page_tunables(const char* tunables, const char* opt_out,
                               const std::string& thp_modes);

// Call first thing in main(), with main's argv. Returns only if no relaunch happened.
void relaunch_with_huge_pages(char** argv);

}  // namespace ebcs
