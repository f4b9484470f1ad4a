// RecentSamples: the window stays at its capacity and keeps the newest
// values, while Count() and Max() cover all of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "aura/Error.h"
#include "core/perf/RecentSamples.h"

namespace aura {
namespace {

std::vector<int> sorted(const RecentSamples<int>& s) {
  std::vector<int> v = s.Values();
  std::sort(v.begin(), v.end());
  return v;
}

TEST(RecentSamplesTest, keepsEveryValueUpToTheCapacity) {
  RecentSamples<int> s(4);
  EXPECT_EQ(s.Count(), 0u);
  EXPECT_TRUE(s.Values().empty());
  for (int v : {3, -7, 5}) s.Add(v);
  EXPECT_EQ(sorted(s), (std::vector<int>{-7, 3, 5}));
  EXPECT_EQ(s.Count(), 3u);
  EXPECT_EQ(s.Max(), 5);
}

TEST(RecentSamplesTest, overTheCapacityKeepsTheNewest) {
  RecentSamples<int> s(4);
  for (int v = 1; v <= 10; ++v) s.Add(v);
  EXPECT_EQ(sorted(s), (std::vector<int>{7, 8, 9, 10}));
  EXPECT_EQ(s.Count(), 10u);
  s.Add(-1);  // over 7, the oldest
  EXPECT_EQ(sorted(s), (std::vector<int>{-1, 8, 9, 10}));
}

TEST(RecentSamplesTest, maxCoversValuesNoLongerKept) {
  RecentSamples<int> s(2);
  for (int v : {-5, 100, -3, -2, -1}) s.Add(v);
  EXPECT_EQ(sorted(s), (std::vector<int>{-2, -1}));
  EXPECT_EQ(s.Max(), 100);
  RecentSamples<int> negative(2);
  negative.Add(-9);
  EXPECT_EQ(negative.Max(), -9);  // not the T{} it starts from
}

TEST(RecentSamplesTest, aMillionValuesStayAtTheDefaultCapacity) {
  RecentSamples<int> s;
  for (int v = 0; v < 1000000; ++v) s.Add(v);
  EXPECT_EQ(s.Values().size(), RecentSamples<int>::kDefaultCapacity);
  EXPECT_EQ(*std::min_element(s.Values().begin(), s.Values().end()),
            1000000 - int(RecentSamples<int>::kDefaultCapacity));
  EXPECT_EQ(s.Count(), 1000000u);
}

TEST(RecentSamplesTest, capacityZeroIsAUsageError) {
  EXPECT_THROW(RecentSamples<int>(0), UsageError);
}

}  // namespace
}  // namespace aura
