// The relaunch decision (common/util/huge_pages.h).
#include <gtest/gtest.h>

#include "common/util/huge_pages.h"

namespace ebcs {
namespace {

const std::string kMadvise = "always [madvise] never";
const std::string kHeap =
    "glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736:glibc.malloc.arena_max=1";
const std::string kOurs = "glibc.malloc.hugetlb=1:" + kHeap;

TEST(HugePages, RelaunchesWithTheTunablesWhenTheKernelOffersHugePagesOnRequest) {
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, kMadvise), kOurs);
  EXPECT_EQ(huge_page_tunables("", nullptr, kMadvise), kOurs);
  EXPECT_EQ(huge_page_tunables(nullptr, "1", kMadvise), kOurs);
}

TEST(HugePages, WithoutHugePagesOnRequestTheHeapTunablesStillApply) {
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, "[always] madvise never"), kHeap);
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, "always madvise [never]"), kHeap);
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, ""), kHeap);
}

TEST(HugePages, KeepsTheUsersOwnTunablesAndAddsOnlyTheOthers) {
  EXPECT_EQ(huge_page_tunables("glibc.malloc.arena_max=2", nullptr, kMadvise),
            "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1:glibc.malloc.mmap_max=0:"
            "glibc.malloc.trim_threshold=68719476736");
  EXPECT_EQ(huge_page_tunables("glibc.malloc.hugetlb=0", nullptr, kMadvise),
            "glibc.malloc.hugetlb=0:" + kHeap);
  // A key is matched whole: glibc.malloc.mmap_max is not glibc.malloc.mmap_threshold.
  EXPECT_EQ(huge_page_tunables("glibc.malloc.mmap_threshold=1", nullptr, "[never]"),
            "glibc.malloc.mmap_threshold=1:" + kHeap);
}

TEST(HugePages, NeverRelaunchesTwice) {
  // What the first relaunch set, in either kernel mode.
  EXPECT_EQ(huge_page_tunables(kOurs.c_str(), nullptr, kMadvise), "");
  EXPECT_EQ(huge_page_tunables(kHeap.c_str(), nullptr, "[never]"), "");
  const std::string user_then_ours = "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1:"
                                     "glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=7";
  EXPECT_EQ(huge_page_tunables(user_then_ours.c_str(), nullptr, kMadvise), "");
}

TEST(HugePages, OptOut) {
  EXPECT_EQ(huge_page_tunables(nullptr, "0", kMadvise), "");
  EXPECT_EQ(huge_page_tunables(nullptr, "0", "[never]"), "");
}

}  // namespace
}  // namespace ebcs
