// The huge-page relaunch decision (common/util/huge_pages.h).
#include <gtest/gtest.h>

#include "common/util/huge_pages.h"

namespace ebcs {
namespace {

const std::string kMadvise = "always [madvise] never";

TEST(HugePages, RelaunchesWithTheTunableWhenTheKernelOffersHugePagesOnRequest) {
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, kMadvise), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(huge_page_tunables("", nullptr, kMadvise), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(huge_page_tunables(nullptr, "1", kMadvise), "glibc.malloc.hugetlb=1");
}

TEST(HugePages, KeepsTheUsersOwnTunables) {
  EXPECT_EQ(huge_page_tunables("glibc.malloc.arena_max=2", nullptr, kMadvise),
            "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1");
}

TEST(HugePages, NeverRelaunchesTwiceNorOverridesTheUser) {
  EXPECT_EQ(huge_page_tunables("glibc.malloc.hugetlb=1", nullptr, kMadvise), "");
  EXPECT_EQ(huge_page_tunables("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=0", nullptr, kMadvise), "");
}

TEST(HugePages, OptOutAndKernelModesWithoutAGain) {
  EXPECT_EQ(huge_page_tunables(nullptr, "0", kMadvise), "");
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, "[always] madvise never"), "");
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, "always madvise [never]"), "");
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, ""), "");
}

}  // namespace
}  // namespace ebcs
