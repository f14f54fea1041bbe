#pragma once
// Transparent huge pages for the heap, and one heap that keeps what it was given (glibc on
// Linux).
//
// Why: the stages allocate a few hundred MB in large arrays and CGAL containers, and on the
// virtualised machines this tool runs on, first touching fresh memory is expensive (about
// 3 ms per MB with 4 KiB pages, measured): for the triangulation of 200k samples, about 120k
// page faults and a quarter of the stage's time (perf). glibc tunables fix it:
//  - glibc.malloc.hugetlb=1 (glibc >= 2.35, only where the kernel gives huge pages on
//    request): transparent huge pages on the heap, about ten times fewer faults;
//  - glibc.malloc.mmap_max=0 and a large glibc.malloc.trim_threshold: large blocks come from
//    the heap and freed memory stays there, so a later stage step (the complex's assembly
//    after the CGAL triangulation is freed, the file writer) reuses it instead of faulting in
//    fresh pages. Memory is returned to the system at exit;
//  - glibc.malloc.arena_max=1: worker threads allocate from the main heap too. A thread's own
//    arena lives in mmap'd 64 MB heaps that glibc unmaps as soon as one empties, whatever the
//    trim threshold, so memory that TBB workers free and allocate again (the per-chunk cell
//    lists, the assembly's buckets) was faulted in afresh each time: a cold ebcs-synthesize
//    at 200k samples took 26,000 page faults with per-thread arenas and 2,000 without, and
//    10% less wall time (3.3-3.7 s against 3.0-3.2 s, 2 cores). Small blocks still come from
//    each thread's lock-free tcache; the large ones that take the heap's lock are few.
// Tunables are read only at process start, so the executables relaunch themselves once, early,
// with those that GLIBC_TUNABLES does not name yet added to it. Results do not depend on it.
//
// Nothing happens when: EBCS_HUGE_PAGES=0 is set; GLIBC_TUNABLES already names every tunable
// (the relaunched process, or a user's own choice: a key the user set keeps the user's value);
// the build has AddressSanitizer (its own allocator); or the platform is not glibc. Huge pages
// are asked for only with "[madvise]" in /sys/kernel/mm/transparent_hugepage/enabled (with
// "[always]" they are used anyway, with "[never]" not at all). If the relaunch fails, the
// process simply goes on.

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
