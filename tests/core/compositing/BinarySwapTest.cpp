// Binary swap on ranks in one process: survivors send exactly
// xy*bpp*(1 - 1/p) bytes, extra ranks their whole image, every round
// composites its partner on the right side, and a plan that does not fit
// the order is rejected. The plans themselves: SwapPlanTest.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <future>
#include <random>
#include <vector>

#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/InProcessGroup.h"
#include "core/compositing/SwapPlan.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

std::vector<CompositeResult> runBinarySwap(InProcessGroup& group, std::vector<Image> images,
                                           const std::vector<int>& order, const SwapPlan& plan) {
  const auto strategy = CreateStrategy("binaryswap");
  std::vector<std::future<CompositeResult>> futures;
  for (int r = 0; r < group.Size(); ++r)
    futures.push_back(std::async(std::launch::async, [&, r] {
      return strategy->Composite(std::move(images[std::size_t(r)]), CompositeContext{group.At(r), order, &plan});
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
      const auto results = runBinarySwap(group, std::vector<Image>(std::size_t(n), Image(format, w, h)), order, plan);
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

TEST(BinarySwap, tilesHoldTheNearestOpaqueRankAtEveryPixel) {
  // Each pixel is opaque on a random set of ranks and transparent on the
  // others, so `over` is exact: the final pixel is the colour of the
  // nearest opaque rank. A fold or round that composited its partner on the
  // wrong side would show a farther rank's colour.
  std::mt19937 rng(5);
  constexpr unsigned w = 16, h = 12;
  for (const int n : {2, 3, 4, 5, 6, 7, 8}) {
    const std::vector<int> order = test::TreeOrder(n, rng);
    const SwapPlan plan = SwapPlanFromTree(order);
    std::vector<Image> images(std::size_t(n), Image(Image::Format::RGBA8, w, h));
    Image expected(Image::Format::RGBA8, w, h);
    for (unsigned y = 0; y < h; ++y)
      for (unsigned x = 0; x < w; ++x)
        for (const int r : order) {  // back to front: the last opaque one wins
          if (rng() % 2) continue;
          const test::Rgba c{std::uint8_t(10 + 30 * r), std::uint8_t(x * 15), std::uint8_t(y * 20), 255};
          std::memcpy(images[std::size_t(r)].Data() + (std::size_t(y) * w + x) * 4, c.data(), 4);
          std::memcpy(expected.Data() + (std::size_t(y) * w + x) * 4, c.data(), 4);
        }
    InProcessGroup group(n);
    const auto results = runBinarySwap(group, std::move(images), order, plan);
    std::vector<int> owners(std::size_t(w) * h, 0);
    for (const CompositeResult& result : results)
      for (const Tile& tile : result.tiles)
        for (unsigned y = 0; y < tile.region.h; ++y)
          for (unsigned x = 0; x < tile.region.w; ++x) {
            const unsigned gx = tile.region.x + x, gy = tile.region.y + y;
            ++owners[std::size_t(gy) * w + gx];
            ASSERT_EQ(test::PixelAt(tile.pixels, x, y), test::PixelAt(expected, gx, gy))
                << "pixel " << gx << "," << gy << " of " << n << " ranks";
          }
    EXPECT_EQ(owners, std::vector<int>(std::size_t(w) * h, 1)) << "every pixel in exactly one tile, " << n << " ranks";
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
