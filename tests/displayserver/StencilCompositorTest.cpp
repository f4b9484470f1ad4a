// Depth compositing at the display (stencil mode): the GL two-pass stencil
// algorithm against the CPU reference, bit for bit; the reference against
// its rule by hand; and stencil mode from the ranks' strategy through the
// wire into the frame assembly.
#include "displayserver/StencilCompositor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "aura/Error.h"
#include "core/gl/RenderContext.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/InProcessGroup.h"
#include "displayserver/FrameAssembly.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

// Any colour (the resolve copies pixels, it does not blend them) and depths
// of every kind: 1.0 where nothing was drawn, exact ties across ranks from
// a small pool (0 and 1 included), values one float step below the pool's
// (closer than a 24-bit depth buffer resolves), and arbitrary floats. The
// GL side uses a 32-bit float depth buffer: no value is quantised.
Tile randomRank(Image::Format format, unsigned w, unsigned h, std::mt19937& rng) {
  Tile t{Region{0, 0, w, h}, Image(format, w, h)};
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (unsigned y = 0; y < h; ++y)
    for (unsigned x = 0; x < w; ++x) t.pixels.Set(x, y, Color(u(rng), u(rng), u(rng), u(rng)));
  constexpr float kPool[] = {0.0f, 0.25f, 0.5f, 0.7500001f, 1.0f};
  t.depth.resize(t.region.Pixels());
  for (float& d : t.depth) {
    const unsigned kind = rng() % 8;
    d = kind == 0 ? 1.0f : kind < 3 ? kPool[rng() % 5] : kind < 5 ? std::nextafter(kPool[1 + rng() % 4], 0.0f) : u(rng);
  }
  return t;
}

// Rank r's colour r+1 (grey 40, 80, ...), opaque.
Tile flatRank(unsigned r, std::vector<float> depth) {
  const unsigned w = unsigned(depth.size());
  Tile t{Region{0, 0, w, 1}, Image(Image::Format::RGBA8, w, 1), Tile::kFinalLayer, std::move(depth)};
  const auto v = std::byte(40 * (r + 1));
  for (std::size_t i = 0; i < t.pixels.ByteSize(); ++i) t.pixels.Data()[i] = i % 4 == 3 ? std::byte{255} : v;
  return t;
}

std::vector<int> winners(const Image& out) {
  std::vector<int> ranks;
  for (unsigned x = 0; x < out.Width(); ++x) ranks.push_back(std::to_integer<int>(out.Data()[4 * x]) / 40 - 1);
  return ranks;
}

TEST(StencilCompositor, theNearestSurfaceWinsAndTiesGoToTheLowerRank) {
  // Per pixel: rank 1 nearest; nobody drew (rank 0's clear colour stays);
  // rank 2 nearest; a tie of ranks 0 and 1; a tie of ranks 1 and 2; rank 1
  // nearer by one float step, which a 24-bit depth buffer would make a tie.
  const float below = std::nextafter(0.01f, 0.0f);
  const std::vector<Tile> ranks{flatRank(0, {0.5f, 1.0f, 0.2f, 0.4f, 0.9f, 0.01f}),
                                flatRank(1, {0.3f, 1.0f, 0.7f, 0.4f, 0.3f, below}),
                                flatRank(2, {0.6f, 1.0f, 0.1f, 0.6f, 0.3f, 1.0f})};
  auto context = test::HeadlessContext();
  const StencilCompositor gl(*context);
  const CpuDepthCompositor cpu;
  const std::vector<int> expected{1, 0, 2, 0, 1, 1};
  EXPECT_EQ(winners(cpu.Resolve(6, 1, Image::Format::RGBA8, ranks)), expected);
  EXPECT_EQ(winners(gl.Resolve(6, 1, Image::Format::RGBA8, ranks)), expected);
}

TEST(StencilCompositor, glEqualsTheCpuReferenceBitForBit) {
  auto context = test::HeadlessContext();
  const StencilCompositor gl(*context);  // one throughout: its framebuffer grows and changes format
  const CpuDepthCompositor cpu;
  std::mt19937 rng(51);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{64u, 48u}, std::pair{3u, 97u}})
      for (unsigned n = 1; n <= 5; ++n) {
        std::vector<Tile> ranks;
        for (unsigned r = 0; r < n; ++r) ranks.push_back(randomRank(format, w, h, rng));
        const Image viaGl = gl.Resolve(w, h, format, ranks);
        const Image viaCpu = cpu.Resolve(w, h, format, ranks);
        ASSERT_EQ(viaGl.ByteSize(), viaCpu.ByteSize());
        EXPECT_EQ(std::memcmp(viaGl.Data(), viaCpu.Data(), viaCpu.ByteSize()), 0)
            << (format == Image::Format::RGBA8 ? "RGBA8 " : "RGBA32F ") << w << "x" << h << " n=" << n;
      }
}

TEST(StencilCompositor, tilesThatAreNotTheWholeFrameWithDepthAreRejected) {
  const CpuDepthCompositor cpu;
  std::mt19937 rng(52);
  std::vector<Tile> ranks{randomRank(Image::Format::RGBA8, 4, 3, rng), randomRank(Image::Format::RGBA8, 4, 3, rng)};
  ranks[1].depth.pop_back();
  try {
    cpu.Resolve(4, 3, Image::Format::RGBA8, ranks);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "aura::DepthCompositor::Resolve(): rank 1's tile (region 4x3+0+0, 11 depths) is not the whole "
                 "4x3+0+0 frame with a depth per pixel");
  }
  EXPECT_THROW(cpu.Resolve(4, 3, Image::Format::RGBA8, {}), UsageError);
  EXPECT_THROW(cpu.Resolve(5, 3, Image::Format::RGBA8, std::span(ranks).first(1)), UsageError);
}

TEST(StencilCompositor, stencilStrategyNeedsTheDepthBuffer) {
  InProcessGroup group(1);
  const std::vector<int> order{0};
  try {
    CreateStrategy("stencil")->Composite(Image(Image::Format::RGBA8, 4, 3), CompositeContext{group.At(0), order});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "aura::StencilStrategy: 0 depths for a 4x3+0+0 image (stencil mode needs the rank's depth buffer)");
  }
}

TEST(StencilCompositor, stencilModeFromTheRanksThroughTheWireEqualsTheReference) {
  auto context = test::HeadlessContext();
  const StencilCompositor gl(*context);
  FrameAssembly::Options options;
  options.depthCompositor = &gl;
  FrameAssembly assembly(options);
  std::mt19937 rng(53);
  constexpr unsigned kW = 17, kH = 11;
  for (unsigned n = 1; n <= 5; ++n) {
    InProcessGroup group{int(n)};
    std::vector<int> order(n);
    for (unsigned r = 0; r < n; ++r) order[r] = int(n - 1 - r);  // not used by stencil mode
    std::vector<Tile> ranks;
    for (unsigned r = 0; r < n; ++r) ranks.push_back(randomRank(Image::Format::RGBA8, kW, kH, rng));
    FrameAssembly::Result result;
    // The strategy sends no peer messages, so the ranks can run one by one;
    // the pieces arrive in reverse rank order.
    for (unsigned r = n; r-- > 0;) {
      CompositeContext ctx{group.At(int(r)), order};
      ctx.depth = ranks[r].depth;
      CompositeResult piece = CreateStrategy("stencil")->Composite(ranks[r].pixels, ctx);
      EXPECT_EQ(group.At(int(r)).MessagesSent(), 0u);
      const DisplayPiece sent{r, n, kW, kH, Image::Format::RGBA8, std::move(piece.tiles)};
      result = assembly.Add(n, UnpackDisplayTiles(PackDisplayTiles(sent, n)), FrameAssembly::Clock::now());
    }
    ASSERT_EQ(result.status, FrameAssembly::Status::Complete) << "n=" << n;
    const Image expected = CpuDepthCompositor().Resolve(kW, kH, Image::Format::RGBA8, ranks);
    EXPECT_EQ(std::memcmp(result.image.Data(), expected.Data(), expected.ByteSize()), 0) << "n=" << n;
  }
}

}  // namespace
}  // namespace aura
