// The huge-page advice: a switch that reads as set, and advice that never changes contents.
#include <gtest/gtest.h>

#include <vector>

#include "nurbsub/kernel/memory.hpp"

namespace nurbsub::test {
namespace {

TEST(HugePages, SwitchReadsAsSetAndAdviceKeepsContents) {
  const bool before = huge_pages();
  for (bool on : {false, true}) {
    set_huge_pages(on);
    EXPECT_EQ(huge_pages(), on);
    std::vector<double> v(std::size_t(4) << 20, 1.5);  // 32 MB: above the advice's threshold
    advise_huge_pages(v.data(), v.size() * sizeof(double));
    advise_huge_pages(nullptr, 1 << 30);  // ignored
    advise_huge_pages(v.data() + 1, 100);  // too small: ignored
    for (std::size_t k = 0; k < v.size(); k += 4093) ASSERT_EQ(v[k], 1.5);
  }
  set_huge_pages(before);
}

}  // namespace
}  // namespace nurbsub::test
