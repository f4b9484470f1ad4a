#include "displayserver/FrameAssembly.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "core/compositing/OverKernels.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

using Clock = FrameAssembly::Clock;
using Ms = std::chrono::milliseconds;
using test::Rgba;

constexpr unsigned kW = 16, kH = 12;

DisplayPiece piece(std::uint32_t rank, std::uint32_t world, std::vector<Tile> tiles = {}) {
  return DisplayPiece{rank, world, kW, kH, Image::Format::RGBA8, std::move(tiles)};
}

// Rank k's strip of the final image in colour k+1 (grey levels 10, 20, ...).
DisplayPiece stripPiece(std::uint32_t rank, std::uint32_t world) {
  const auto v = std::uint8_t(10 * (rank + 1));
  return piece(rank, world, {test::SolidTile(StripRegion(rank, world, kW, kH), {v, v, v, 255})});
}

std::string rejection(FrameAssembly& assembly, std::uint64_t frame, DisplayPiece p) {
  try {
    assembly.Add(frame, std::move(p), Clock::now());
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(FrameAssembly, piecesInAnyOrderCompleteTheFrameExactlyOnce) {
  FrameAssembly assembly({});
  const auto t = Clock::now();
  int completions = 0;
  for (const std::uint32_t rank : {2u, 0u, 3u, 1u}) {
    const auto r = assembly.Add(7, stripPiece(rank, 4), t);
    if (r.status == FrameAssembly::Status::Complete) {
      ++completions;
      EXPECT_EQ(rank, 1u);
      EXPECT_EQ(r.image.Width(), kW);
      EXPECT_EQ(r.image.Height(), kH);
    } else {
      EXPECT_EQ(r.status, FrameAssembly::Status::Pending);
    }
  }
  EXPECT_EQ(completions, 1);
  EXPECT_EQ(assembly.InFlight(), 0u);
  EXPECT_EQ(rejection(assembly, 7, stripPiece(3, 4)), "frame 7: rank 3 sent its tiles twice");
  EXPECT_TRUE(assembly.Expire(t + Ms(100000)).empty());
}

TEST(FrameAssembly, finishedTilesArePlacedByTheirRegion) {
  FrameAssembly assembly({});
  FrameAssembly::Result r;
  for (std::uint32_t rank = 0; rank < 3; ++rank) r = assembly.Add(0, stripPiece(rank, 3), Clock::now());
  ASSERT_EQ(r.status, FrameAssembly::Status::Complete);
  // Strips of 12 rows in 3: rows 0-3, 4-7, 8-11.
  for (unsigned y = 0; y < kH; ++y) {
    const auto v = std::uint8_t(10 * (y / 4 + 1));
    EXPECT_EQ(test::PixelAt(r.image, 0, y), (Rgba{v, v, v, 255})) << "row " << y;
    EXPECT_EQ(test::PixelAt(r.image, kW - 1, y), (Rgba{v, v, v, 255})) << "row " << y;
  }
}

TEST(FrameAssembly, rankWithoutTilesCountsAsDelivered) {
  FrameAssembly assembly({});
  const Region all{0, 0, kW, kH};
  EXPECT_EQ(assembly.Add(1, piece(1, 2), Clock::now()).status, FrameAssembly::Status::Pending);
  const auto r = assembly.Add(1, piece(0, 2, {test::SolidTile(all, {1, 2, 3, 4})}), Clock::now());
  ASSERT_EQ(r.status, FrameAssembly::Status::Complete);
  EXPECT_EQ(test::PixelAt(r.image, 5, 5), (Rgba{1, 2, 3, 4}));
}

TEST(FrameAssembly, normalModeLayersCompositeBackToFront) {
  FrameAssembly assembly({});
  const Region all{0, 0, kW, kH};
  Image middle = test::Solid(kW, kH, {0, 0, 0, 0});  // green on the left half only
  for (unsigned y = 0; y < kH; ++y)
    for (unsigned x = 0; x < kW / 2; ++x) std::memcpy(middle.Data() + (y * kW + x) * 4, Rgba{0, 255, 0, 255}.data(), 4);
  // The ranks' positions in the visibility order differ from their numbers.
  const auto t = Clock::now();
  EXPECT_EQ(assembly.Add(3, piece(0, 3, {test::SolidTile(all, {0, 0, 128, 128}, 2)}), t).status,
            FrameAssembly::Status::Pending);
  EXPECT_EQ(assembly.Add(3, piece(2, 3, {Tile{all, middle, 1}}), t).status, FrameAssembly::Status::Pending);
  const auto r = assembly.Add(3, piece(1, 3, {test::SolidTile(all, {255, 0, 0, 255}, 0)}), t);
  ASSERT_EQ(r.status, FrameAssembly::Status::Complete);
  // Half-transparent blue (layer 2, nearest) over green (left) or red (right).
  const std::uint8_t behind = MulDiv255(255, 255 - 128);
  EXPECT_EQ(test::PixelAt(r.image, 0, 0), (Rgba{0, behind, 128, 255}));
  EXPECT_EQ(test::PixelAt(r.image, kW - 1, kH - 1), (Rgba{behind, 0, 128, 255}));
}

TEST(FrameAssembly, backgroundIsCompositedBehindOnce) {
  FrameAssembly::Options options;
  options.background = Color(0.0f, 0.0f, 1.0f, 1.0f);
  FrameAssembly assembly(options);
  const Region left{0, 0, kW / 2, kH}, right{kW / 2, 0, kW / 2, kH};
  assembly.Add(0, piece(0, 2, {test::SolidTile(left, {100, 0, 0, 255})}), Clock::now());
  const auto r = assembly.Add(0, piece(1, 2, {test::SolidTile(right, {0, 0, 0, 0})}), Clock::now());
  ASSERT_EQ(r.status, FrameAssembly::Status::Complete);
  EXPECT_EQ(test::PixelAt(r.image, 0, 0), (Rgba{100, 0, 0, 255}));    // opaque: background hidden
  EXPECT_EQ(test::PixelAt(r.image, kW - 1, 0), (Rgba{0, 0, 255, 255}));  // transparent: background shows
}

TEST(FrameAssembly, rankOutsideTheWorldIsRejected) {
  FrameAssembly assembly({});
  EXPECT_EQ(rejection(assembly, 4, piece(3, 3)), "frame 4: rank 3 is outside the world of 3 ranks");
  EXPECT_EQ(rejection(assembly, 4, piece(0, 0)), "frame 4: rank 0 is outside the world of 0 ranks");
  EXPECT_EQ(assembly.InFlight(), 0u);
}

TEST(FrameAssembly, worldLargerThanASessionIsRejectedBeforeItSizesAnything) {
  FrameAssembly assembly({});
  EXPECT_EQ(rejection(assembly, 0, piece(0, 20'000'000)), "frame 0: rank 0 says the world has 20000000 ranks (at most 4096)");
  EXPECT_EQ(rejection(assembly, 0, piece(0, kMaxWorldSize + 1)), "frame 0: rank 0 says the world has 4097 ranks (at most 4096)");
  EXPECT_EQ(assembly.InFlight(), 0u);
  EXPECT_EQ(assembly.Add(0, piece(kMaxWorldSize - 1, kMaxWorldSize), Clock::now()).status,
            FrameAssembly::Status::Pending);
}

TEST(FrameAssembly, duplicateRankIsRejectedAndTheFrameStillCompletes) {
  FrameAssembly assembly({});
  assembly.Add(2, stripPiece(0, 2), Clock::now());
  EXPECT_EQ(rejection(assembly, 2, stripPiece(0, 2)), "frame 2: rank 0 sent its tiles twice");
  EXPECT_EQ(assembly.Add(2, stripPiece(1, 2), Clock::now()).status, FrameAssembly::Status::Complete);
}

TEST(FrameAssembly, inconsistentPiecesAreRejectedWithExactMessages) {
  FrameAssembly assembly({});
  assembly.Add(5, stripPiece(0, 4), Clock::now());
  EXPECT_EQ(rejection(assembly, 5, stripPiece(1, 3)),
            "frame 5: rank 1 says the world has 3 ranks, the frame's first piece said 4");
  DisplayPiece smaller = piece(1, 4);
  smaller.height = kH - 4;
  EXPECT_EQ(rejection(assembly, 5, smaller),
            "frame 5: rank 1 sends a 16x8 RGBA8 image, the frame's first piece is 16x12 RGBA8");
  DisplayPiece floats = piece(1, 4);
  floats.format = Image::Format::RGBA32F;
  EXPECT_EQ(rejection(assembly, 5, floats),
            "frame 5: rank 1 sends a 16x12 RGBA32F image, the frame's first piece is 16x12 RGBA8");
  EXPECT_EQ(rejection(assembly, 5, piece(1, 4, {test::SolidTile(Region{8, 0, 16, 4}, {1, 1, 1, 1})})),
            "frame 5: rank 1: tile 0: region 16x4+8+0 is outside the 16x12 image");
  EXPECT_EQ(rejection(assembly, 5, piece(1, 4, {test::SolidTile(Region{0, 0, 4, 4}, {1, 1, 1, 1}, -2)})),
            "frame 5: rank 1: tile 0: layer -2 (expected -1 or a position >= 0)");
  DisplayPiece empty = piece(1, 4);
  empty.width = 0;
  EXPECT_EQ(rejection(assembly, 5, empty), "frame 5: rank 1: image size 0x12 (expected 1..16384 each)");
  EXPECT_EQ(assembly.InFlight(), 1u);
}

TEST(FrameAssembly, expectedWorldSizeIsEnforced) {
  FrameAssembly::Options options;
  options.expectWorldSize = 4;
  FrameAssembly assembly(options);
  EXPECT_EQ(rejection(assembly, 0, stripPiece(0, 2)), "frame 0: rank 0 says the world has 2 ranks, expected 4");
}

TEST(FrameAssembly, missingRanksAreListedAfterTheDeadline) {
  FrameAssembly::Options options;
  options.timeout = Ms(500);
  FrameAssembly assembly(options);
  const auto t = Clock::now();
  assembly.Add(12, stripPiece(1, 4), t);
  assembly.Add(12, stripPiece(0, 4), t + Ms(10));
  assembly.Add(13, stripPiece(0, 4), t + Ms(100));
  EXPECT_TRUE(assembly.Expire(t + Ms(499)).empty());
  const auto dropped = assembly.Expire(t + Ms(500));
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].frame, 12u);
  EXPECT_EQ(dropped[0].missing, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(dropped[0].Describe(), "frame 12 incomplete after 500 ms: missing ranks 2, 3");
  EXPECT_EQ(assembly.InFlight(), 1u);
  // A straggler of the dropped frame does not start it again.
  EXPECT_EQ(assembly.Add(12, stripPiece(2, 4), t + Ms(600)).status, FrameAssembly::Status::Late);
  // A straggler is checked all the same, so its world size can be trusted.
  EXPECT_EQ(rejection(assembly, 12, piece(0, 20'000'000)), "frame 12: rank 0 says the world has 20000000 ranks (at most 4096)");
  EXPECT_EQ(assembly.InFlight(), 1u);
  const auto later = assembly.Expire(t + Ms(700));
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].Describe(), "frame 13 incomplete after 600 ms: missing ranks 1, 2, 3");
}

TEST(FrameAssembly, oldestFrameIsDroppedBeyondTheFramesInFlight) {
  FrameAssembly::Options options;
  options.maxInFlight = 2;
  FrameAssembly assembly(options);
  const auto t = Clock::now();
  assembly.Add(0, stripPiece(0, 2), t);
  assembly.Add(1, stripPiece(1, 2), t + Ms(1));
  assembly.Add(2, stripPiece(0, 2), t + Ms(2));
  EXPECT_EQ(assembly.InFlight(), 2u);
  const auto dropped = assembly.Expire(t + Ms(3));
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].Describe(), "frame 0 incomplete after 2 ms: missing ranks 1");
  EXPECT_EQ(assembly.Add(1, stripPiece(0, 2), t + Ms(4)).status, FrameAssembly::Status::Complete);
}

// A whole-frame tile of colour c with one depth d everywhere (stencil mode).
Tile depthTile(Rgba c, float d, Region region = Region{0, 0, kW, kH}) { return test::DepthTile(region, c, d); }

TEST(FrameAssembly, depthFramesResolveByDepthAndTakeOnlyWholeDepthPieces) {
  FrameAssembly::Options options;
  options.background = Color(0.0f, 0.0f, 1.0f, 1.0f);
  FrameAssembly assembly(options);
  const auto t = Clock::now();
  EXPECT_EQ(rejection(assembly, 1, piece(0, 2, {depthTile({9, 9, 9, 255}, 0.5f, Region{0, 0, kW, 1})})),
            "frame 1: rank 0: a piece with depth holds the tile 16x1+0+0 (expected one tile, of the whole 16x12 "
            "image)");
  EXPECT_EQ(rejection(assembly, 1, piece(0, 2, {depthTile({9, 9, 9, 255}, 0.5f), depthTile({9, 9, 9, 255}, 0.5f)})),
            "frame 1: rank 0: a piece with depth holds 2 tiles (expected one tile, of the whole 16x12 image)");
  Tile short_ = depthTile({9, 9, 9, 255}, 0.5f);
  short_.depth.pop_back();
  EXPECT_EQ(rejection(assembly, 1, piece(0, 2, {short_})), "frame 1: rank 0: tile 0: 191 depths for region 16x12+0+0");

  // Rank 1 is nearer on the left half; elsewhere rank 0's transparent clear
  // colour (depth 1) wins the tie and the background shows through.
  Tile near = depthTile({0, 200, 0, 255}, 1.0f);
  for (unsigned y = 0; y < kH; ++y)
    for (unsigned x = 0; x < kW / 2; ++x) near.depth[y * kW + x] = 0.25f;
  EXPECT_EQ(assembly.Add(1, piece(0, 2, {depthTile({0, 0, 0, 0}, 1.0f)}), t).status, FrameAssembly::Status::Pending);
  EXPECT_EQ(rejection(assembly, 1, stripPiece(1, 2)), "frame 1: rank 1 sends no depth, the frame's first piece does");
  const auto done = assembly.Add(1, piece(1, 2, {near}), t);
  ASSERT_EQ(done.status, FrameAssembly::Status::Complete);
  EXPECT_EQ(test::PixelAt(done.image, 0, 0), (Rgba{0, 200, 0, 255}));
  EXPECT_EQ(test::PixelAt(done.image, kW - 1, kH - 1), (Rgba{0, 0, 255, 255}));

  EXPECT_EQ(assembly.Add(2, stripPiece(0, 2), t).status, FrameAssembly::Status::Pending);
  EXPECT_EQ(rejection(assembly, 2, piece(1, 2, {depthTile({1, 1, 1, 1}, 0.5f)})),
            "frame 2: rank 1 sends depth, the frame's first piece does not");
}

}  // namespace
}  // namespace aura
