#include "displayserver/FrameAssembly.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "core/base/Bytes.h"
#include "core/compositing/OverKernels.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

using Clock = FrameAssembly::Clock;
using Ms = std::chrono::milliseconds;
using test::Rgba;

constexpr unsigned kW = 16, kH = 12;

Tile tile(Region region, Rgba c, int layer = Tile::kFinalLayer) {
  return Tile{region, test::Solid(region.w, region.h, c), layer};
}

DisplayPiece piece(std::uint32_t rank, std::uint32_t world, std::vector<Tile> tiles = {}) {
  return DisplayPiece{rank, world, kW, kH, Image::Format::RGBA8, std::move(tiles)};
}

// Rank k's strip of the final image in colour k+1 (grey levels 10, 20, ...).
DisplayPiece stripPiece(std::uint32_t rank, std::uint32_t world) {
  const auto v = std::uint8_t(10 * (rank + 1));
  return piece(rank, world, {tile(StripRegion(rank, world, kW, kH), {v, v, v, 255})});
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
  const auto r = assembly.Add(1, piece(0, 2, {tile(all, {1, 2, 3, 4})}), Clock::now());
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
  EXPECT_EQ(assembly.Add(3, piece(0, 3, {tile(all, {0, 0, 128, 128}, 2)}), t).status,
            FrameAssembly::Status::Pending);
  EXPECT_EQ(assembly.Add(3, piece(2, 3, {Tile{all, middle, 1}}), t).status, FrameAssembly::Status::Pending);
  const auto r = assembly.Add(3, piece(1, 3, {tile(all, {255, 0, 0, 255}, 0)}), t);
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
  assembly.Add(0, piece(0, 2, {tile(left, {100, 0, 0, 255})}), Clock::now());
  const auto r = assembly.Add(0, piece(1, 2, {tile(right, {0, 0, 0, 0})}), Clock::now());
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
  EXPECT_EQ(rejection(assembly, 5, piece(1, 4, {tile(Region{8, 0, 16, 4}, {1, 1, 1, 1})})),
            "frame 5: rank 1: tile 0: region 16x4+8+0 is outside the 16x12 image");
  EXPECT_EQ(rejection(assembly, 5, piece(1, 4, {tile(Region{0, 0, 4, 4}, {1, 1, 1, 1}, -2)})),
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

TEST(FrameAssembly, displayTilesRoundTripThroughTheWire) {
  DisplayPiece p = piece(2, 3, {tile(Region{1, 2, 3, 4}, {9, 8, 7, 6}, 1), tile(Region{0, 0, 0, 0}, {0, 0, 0, 0})});
  const net::Message m = PackDisplayTiles(p, 42);
  EXPECT_EQ(m.type, net::MessageType::DisplayTiles);
  EXPECT_EQ(m.frame, 42u);
  EXPECT_EQ(m.payload.size(), 21u + 2 * 21 + 3 * 4 * 4);
  const DisplayPiece q = UnpackDisplayTiles(m);
  EXPECT_EQ(q.rank, 2u);
  EXPECT_EQ(q.worldSize, 3u);
  EXPECT_EQ(q.width, kW);
  EXPECT_EQ(q.height, kH);
  EXPECT_EQ(q.format, Image::Format::RGBA8);
  ASSERT_EQ(q.tiles.size(), 2u);
  EXPECT_EQ(q.tiles[0].region, (Region{1, 2, 3, 4}));
  EXPECT_EQ(q.tiles[0].layer, 1);
  EXPECT_EQ(test::PixelAt(q.tiles[0].pixels, 2, 3), (Rgba{9, 8, 7, 6}));
  EXPECT_TRUE(q.tiles[1].region.Empty());
}

TEST(FrameAssembly, malformedDisplayTilesNameTheField) {
  net::Message m = PackDisplayTiles(piece(0, 1, {tile(Region{0, 0, 2, 2}, {1, 1, 1, 1})}), 0);
  m.payload.resize(m.payload.size() - 1);
  try {
    UnpackDisplayTiles(m);
    FAIL() << "accepted";
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(), "DisplayTiles message: tile 0: pixels: 2x2 RGBA8 pixels need more than the 15 bytes left");
  }
  ByteWriter w;
  for (std::uint32_t v : {0u, 1u, kW, kH}) w.Put(v);
  w.Put(std::uint8_t(0));
  w.Put(std::uint32_t(1000000));
  try {
    UnpackDisplayTiles(net::Message{net::MessageType::DisplayTiles, 0, w.Take()});
    FAIL() << "accepted";
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(), "DisplayTiles message: tile count: 1000000 tiles need more than the 0 bytes left");
  }
}

// A whole-frame tile of colour c with one depth d everywhere (stencil mode).
Tile depthTile(Rgba c, float d, Region region = Region{0, 0, kW, kH}) {
  Tile t = tile(region, c);
  t.depth.assign(region.Pixels(), d);
  return t;
}

TEST(FrameAssembly, depthPlanesRoundTripAndTilesWithoutOneKeepTheirFormerBytes) {
  Tile t = depthTile({1, 2, 3, 4}, 0.5f, Region{0, 0, 2, 2});
  t.depth[3] = 0.25f;
  const net::Message m = PackDisplayTiles(piece(0, 1, {t}), 9);
  EXPECT_EQ(m.payload.size(), 21u + 21 + 4 * 4 + 4 * 4);
  EXPECT_EQ(m.payload[21 + 20], std::byte{0x80});  // the format byte: RGBA8 with the depth flag
  const DisplayPiece q = UnpackDisplayTiles(m);
  ASSERT_EQ(q.tiles.size(), 1u);
  EXPECT_EQ(q.tiles[0].depth, (std::vector<float>{0.5f, 0.5f, 0.5f, 0.25f}));
  EXPECT_EQ(test::PixelAt(q.tiles[0].pixels, 1, 1), (Rgba{1, 2, 3, 4}));

  // A tile as written before depth existed: format byte 0, no plane.
  ByteWriter w;
  for (std::uint32_t v : {0u, 1u, kW, kH}) w.Put(v);
  w.Put(std::uint8_t(0));
  w.Put(std::uint32_t(1));
  w.Put(std::int32_t(-1));
  for (std::uint32_t v : {0u, 0u, 1u, 1u}) w.Put(v);
  w.Put(std::uint8_t(0));
  w.PutArray(std::array<std::uint8_t, 4>{5, 6, 7, 8}.data(), 4);
  const net::Message old{net::MessageType::DisplayTiles, 0, w.Take()};
  const DisplayPiece o = UnpackDisplayTiles(old);
  ASSERT_EQ(o.tiles.size(), 1u);
  EXPECT_TRUE(o.tiles[0].depth.empty());
  EXPECT_EQ(test::PixelAt(o.tiles[0].pixels, 0, 0), (Rgba{5, 6, 7, 8}));
  EXPECT_EQ(PackDisplayTiles(o, 0).payload, old.payload);
}

TEST(FrameAssembly, malformedDepthPlanesNameTheField) {
  const auto rejected = [](net::Message m) {
    try {
      UnpackDisplayTiles(m);
    } catch (const DecodeError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const net::Message good = PackDisplayTiles(piece(0, 1, {depthTile({1, 1, 1, 1}, 0.5f, Region{0, 0, 2, 2})}), 0);
  net::Message truncated = good;
  truncated.payload.resize(good.payload.size() - 1);
  EXPECT_EQ(rejected(truncated),
            "DisplayTiles message: tile 0: pixels: 2x2 RGBA8+depth pixels need more than the 31 bytes left");
  net::Message outside = good;
  const float bad = 1.5f;
  std::memcpy(outside.payload.data() + good.payload.size() - 4, &bad, 4);
  EXPECT_EQ(rejected(outside),
            "DisplayTiles message: tile 0: depth: pixel 3 is 1.500000 (expected a window depth in [0, 1])");
  net::Message nan = good;
  const float notANumber = std::nanf("");
  std::memcpy(nan.payload.data() + good.payload.size() - 8, &notANumber, 4);
  EXPECT_NE(rejected(nan).find("tile 0: depth: pixel 2 is "), std::string::npos) << rejected(nan);
  net::Message flags = good;
  flags.payload[21 + 20] = std::byte{0x42};
  EXPECT_EQ(rejected(flags), "DisplayTiles message: tile 0: format: unknown value 66");
}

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
