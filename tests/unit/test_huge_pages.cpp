// The huge-page relaunch decision (common/util/huge_pages.h).
#include <gtest/gtest.h>

#include "common/util/huge_pages.h"

namespace ebcs {
namespace {

const std::string kMadvise = "always [madvise] never";
const std::string kOurs =
    "glibc.malloc.hugetlb=1:glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736";

TEST(HugePages, RelaunchesWithTheTunableWhenTheKernelOffersHugePagesOnRequest) {
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, kMadvise), kOurs);
  EXPECT_EQ(huge_page_tunables("", nullptr, kMadvise), kOurs);
  EXPECT_EQ(huge_page_tunables(nullptr, "1", kMadvise), kOurs);
}

TEST(HugePages, KeepsTheUsersOwnTunables) {
  EXPECT_EQ(huge_page_tunables("glibc.malloc.arena_max=2", nullptr, kMadvise),
            "glibc.malloc.arena_max=2:" + kOurs);
}

TEST(HugePages, NeverRelaunchesTwiceNorOverridesTheUser) {
  EXPECT_EQ(huge_page_tunables("glibc.malloc.hugetlb=1", nullptr, kMadvise), "");
  EXPECT_EQ(
      huge_page_tunables("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=0", nullptr, kMadvise), "");
}

TEST(HugePages, OptOutAndKernelModesWithoutAGain) {
  EXPECT_EQ(huge_page_tunables(nullptr, "0", kMadvise), "");
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, "[always] madvise never"), "");
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, "always madvise [never]"), "");
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, ""), "");
}

}  // namespace
}  // namespace ebcs
