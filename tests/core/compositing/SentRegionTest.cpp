// What the tile strategies send to the display: the finished tiles whole
// with sparse off, cropped to their pixels with alpha != 0 with a sparse
// setting (SentRegion), and the same final image either way.
#include <gtest/gtest.h>

#include <cstring>
#include <future>
#include <string>
#include <vector>

#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/CpuCompositor.h"
#include "core/compositing/InProcessGroup.h"

namespace aura {
namespace {

constexpr unsigned kW = 64, kH = 48;
constexpr Region kSquare{10, 12, 6, 4};  // the only pixels with alpha != 0

// Rank 1's image holds kSquare, half opaque; the others are transparent.
std::vector<Tile> tilesOf(const StrategyInfo& info, int n, Sparse sparse) {
  InProcessGroup group(n);
  std::vector<int> order;
  for (int r = 0; r < n; ++r) order.push_back(r);
  const auto strategy = info.create();
  std::vector<std::future<CompositeResult>> futures;
  for (int r = 0; r < n; ++r)
    futures.push_back(std::async(std::launch::async, [&, r] {
      Image image(Image::Format::RGBA8, kW, kH);
      if (r == 1)
        for (unsigned y = kSquare.y; y < kSquare.y + kSquare.h; ++y)
          for (unsigned x = kSquare.x; x < kSquare.x + kSquare.w; ++x) image.Set(x, y, Color(0.5f, 0.25f, 0.0f, 0.5f));
      return strategy->Composite(std::move(image),
                                 CompositeContext{.comm = group.At(r), .order = order, .sparse = sparse});
    }));
  std::vector<Tile> tiles;
  for (auto& f : futures)
    for (Tile& t : f.get().tiles) tiles.push_back(std::move(t));
  return tiles;
}

TEST(SentRegion, sparseTilesHoldOnlyTheirActivePixelsAndGiveTheSameImage) {
  for (const StrategyInfo& info : Strategies()) {
    if (!info.producesTiles || info.needsDepth) continue;
    for (const int n : {2, 3, 4}) {
      const std::string what = std::string(info.name) + " n=" + std::to_string(n);
      const std::vector<Tile> dense = tilesOf(info, n, Sparse::Off);
      std::size_t denseArea = 0;
      for (const Tile& t : dense) denseArea += t.region.Pixels();
      EXPECT_EQ(denseArea, std::size_t(kW) * kH) << what << ": the dense tiles cover the frame";
      for (const Sparse sparse : {Sparse::Rect, Sparse::Rle}) {
        const std::vector<Tile> sent = tilesOf(info, n, sparse);
        ASSERT_FALSE(sent.empty()) << what;
        std::size_t area = 0;
        for (const Tile& t : sent) {
          EXPECT_TRUE(Contains(kSquare, t.region)) << what << ": tile " << t.region.ToString();
          area += t.region.Pixels();
        }
        EXPECT_EQ(area, kSquare.Pixels()) << what << ": the tiles add up to the square";
        EXPECT_LE(sent.size(), dense.size()) << what;
        const Image a = AssembleFinalImage(kW, kH, Image::Format::RGBA8, dense, CpuCompositor());
        const Image b = AssembleFinalImage(kW, kH, Image::Format::RGBA8, sent, CpuCompositor());
        EXPECT_EQ(std::memcmp(a.Data(), b.Data(), a.ByteSize()), 0) << what;
      }
    }
  }
}

}  // namespace
}  // namespace aura
