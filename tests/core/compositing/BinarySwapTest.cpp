// Binary swap on ranks in one process: survivors send exactly
// xy*bpp*(1 - 1/p) bytes, extra ranks their whole image, and a plan that
// does not fit the order is rejected. The plans themselves: SwapPlanTest.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <future>
#include <random>
#include <vector>

#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/InProcessGroup.h"
#include "core/compositing/SwapPlan.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

std::vector<CompositeResult> runBinarySwap(InProcessGroup& group, Image::Format format, unsigned w, unsigned h,
                                           const std::vector<int>& order, const SwapPlan& plan) {
  const auto strategy = CreateStrategy("binaryswap");
  std::vector<std::future<CompositeResult>> futures;
  for (int r = 0; r < group.Size(); ++r)
    futures.push_back(std::async(std::launch::async, [&, r] {
      return strategy->Composite(Image(format, w, h), CompositeContext{group.At(r), order, &plan});
    }));
  std::vector<CompositeResult> results;
  for (auto& f : futures) results.push_back(f.get());
  return results;
}

TEST(BinarySwap, swapRoundsSendXyBppTimesOneMinusOneOverPExactly) {
  std::mt19937 rng(12);
  constexpr unsigned w = 64, h = 48;
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const int n : {1, 2, 3, 4, 5, 6, 7, 8, 16}) {
      const auto p = std::bit_floor(std::uint64_t(n));
      const std::uint64_t frameBytes = std::uint64_t(w) * h * BytesPerPixel(format);
      const std::vector<int> order = test::TreeOrder(n, rng);
      const SwapPlan plan = SwapPlanFromTree(order);
      InProcessGroup group(n);
      const auto results = runBinarySwap(group, format, w, h, order, plan);
      for (int r = 0; r < n; ++r) {
        const Communicator& c = group.At(r);
        if (plan.ranks[std::size_t(r)].foldTo >= 0) {
          EXPECT_EQ(c.BytesSent(), frameBytes) << "extra rank " << r << " of " << n;
          EXPECT_EQ(c.MessagesSent(), 1u);
          EXPECT_TRUE(results[std::size_t(r)].tiles.empty());
          continue;
        }
        EXPECT_EQ(c.BytesSent() * p, frameBytes * (p - 1)) << "rank " << r << " of " << n;
        EXPECT_EQ(c.MessagesSent(), std::uint64_t(std::countr_zero(p)));
        const std::uint64_t folded = plan.ranks[std::size_t(r)].foldFrom >= 0 ? frameBytes : 0;
        EXPECT_EQ(c.BytesReceived() * p, (frameBytes * (p - 1)) + folded * p) << "rank " << r << " of " << n;
        ASSERT_EQ(results[std::size_t(r)].tiles.size(), 1u);
        EXPECT_EQ(results[std::size_t(r)].tiles[0].region.Pixels() * p, std::uint64_t(w) * h);
      }
    }
}

TEST(BinarySwap, strategyRejectsAPlanThatDoesNotFitTheOrder) {
  const std::vector<int> order{0, 2, 1, 3};
  std::vector<int> inOrder{0, 1, 2, 3};
  const SwapPlan plan = SwapPlanFromTree(inOrder);
  InProcessGroup group(4);
  const auto strategy = CreateStrategy("binaryswap");
  EXPECT_EQ(test::UsageErrorOf([&] {
              strategy->Composite(Image(Image::Format::RGBA8, 4, 4), CompositeContext{group.At(0), order, &plan});
            }),
            "aura::ValidateSwapPlan(): round 0: rank 0 and rank 1 are not adjacent in the order on the sides they "
            "claim");
}

}  // namespace
}  // namespace aura
