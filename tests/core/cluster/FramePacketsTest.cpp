// The DisplayTiles packet (core/cluster/FramePackets.h): a rank's tiles of
// one frame, for the display server.
#include "core/cluster/FramePackets.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "core/base/Bytes.h"
#include "support/CompositingSupport.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

using test::Rgba;

constexpr unsigned kW = 16, kH = 12;

DisplayPiece piece(std::uint32_t rank, std::uint32_t world, std::vector<Tile> tiles = {}) {
  return DisplayPiece{rank, world, kW, kH, Image::Format::RGBA8, std::move(tiles)};
}

TEST(FramePackets, displayTilesRoundTripThroughTheWire) {
  DisplayPiece p =
      piece(2, 3, {test::SolidTile(Region{1, 2, 3, 4}, {9, 8, 7, 6}, 1), test::SolidTile(Region{0, 0, 0, 0}, {0, 0, 0, 0})});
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

// compress="lz4": the same payload as an LZ4 block, smaller for a flat
// tile, decompressed to at most the display's bound.
TEST(FramePackets, anLz4DisplayTilesMessageCarriesTheSamePiece) {
  const DisplayPiece p = piece(1, 2, {test::SolidTile(Region{0, 0, kW, kH}, {0, 0, 0, 0}, 1)});
  const net::Message plain = PackDisplayTiles(p, 7);
  const net::Message m = PackDisplayTiles(p, 7, Compress::Lz4);
  EXPECT_EQ(m.type, net::MessageType::DisplayTilesLz4);
  EXPECT_EQ(m.frame, 7u);
  EXPECT_LT(m.payload.size(), plain.payload.size() / 4);
  const DisplayPiece q = UnpackDisplayTiles(m);
  ASSERT_EQ(q.tiles.size(), 1u);
  EXPECT_EQ(q.rank, 1u);
  EXPECT_EQ(q.tiles[0].layer, 1);
  EXPECT_EQ(std::memcmp(q.tiles[0].pixels.Data(), p.tiles[0].pixels.Data(), p.tiles[0].pixels.ByteSize()), 0);
  try {
    UnpackDisplayTiles(m, plain.payload.size() - 1);
    FAIL() << "accepted";
  } catch (const DecodeError& e) {
    EXPECT_EQ(std::string(e.what()), "DisplayTiles message: LZ4 size " + std::to_string(plain.payload.size()) +
                                         " above the " + std::to_string(plain.payload.size() - 1) +
                                         " bytes expected at most");
  }
}

// compress="auto" on the display link: LZ4 on a slow link, dense on a fast
// one once the first message has been probed, dense at an unknown rate;
// the same piece either way.
TEST(FramePackets, autoPacksDisplayTilesAsTheLinkModelDecides) {
  const DisplayPiece p = piece(1, 2, {test::SolidTile(Region{0, 0, kW, kH}, {0, 0, 0, 0}, 1)});
  const net::Message plain = PackDisplayTiles(p, 7);
  EXPECT_EQ(DisplayTilesBytes(p), plain.payload.size());
  const auto typeOf = [&](LinkModel& links, std::optional<double> rate) {
    const net::Message m = PackDisplayTilesAuto(p, 7, links, rate);
    const DisplayPiece q = UnpackDisplayTiles(m);
    EXPECT_EQ(std::memcmp(q.tiles.at(0).pixels.Data(), p.tiles[0].pixels.Data(), p.tiles[0].pixels.ByteSize()), 0);
    return m.type;
  };
  LinkModel unknown(0), slow(0), fast(0);  // a small piece: every rate sample counts
  EXPECT_EQ(typeOf(unknown, std::nullopt), net::MessageType::DisplayTiles);
  for (int frame = 0; frame < 3; ++frame) EXPECT_EQ(typeOf(slow, 1e6), net::MessageType::DisplayTilesLz4) << frame;
  EXPECT_EQ(typeOf(fast, 1e13), net::MessageType::DisplayTilesLz4);  // the probe
  for (int frame = 1; frame < 3; ++frame) EXPECT_EQ(typeOf(fast, 1e13), net::MessageType::DisplayTiles) << frame;
  EXPECT_TRUE(fast.Ratio(LinkModel::kDisplayLink));
}

TEST(FramePackets, malformedDisplayTilesNameTheField) {
  net::Message m = PackDisplayTiles(piece(0, 1, {test::SolidTile(Region{0, 0, 2, 2}, {1, 1, 1, 1})}), 0);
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

TEST(FramePackets, depthPlanesRoundTripAndTilesWithoutOneKeepTheirFormerBytes) {
  Tile t = test::DepthTile(Region{0, 0, 2, 2}, {1, 2, 3, 4}, 0.5f);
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

TEST(FramePackets, malformedDepthPlanesNameTheField) {
  const auto rejected = [](net::Message m) {
    try {
      UnpackDisplayTiles(m);
    } catch (const DecodeError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const net::Message good = PackDisplayTiles(piece(0, 1, {test::DepthTile(Region{0, 0, 2, 2}, {1, 1, 1, 1}, 0.5f)}), 0);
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

}  // namespace
}  // namespace aura

namespace aura {
namespace {

InputEvent drag(double x, double y, double time) {
  InputEvent e;
  e.kind = InputEvent::Kind::MouseMove;
  e.x = x;
  e.y = y;
  e.time = time;
  return e;
}

TEST(FramePackets, displayInputCarriesEveryFieldAndTheTime) {
  InputEvent press;
  press.kind = InputEvent::Kind::MouseButton;
  press.key = 1;
  press.action = 1;
  press.mods = 4;
  press.x = 10.5;
  press.time = 1234.25;
  const net::Message m = PackDisplayInput({press, drag(-3, 7, 1234.5)});
  EXPECT_EQ(m.type, net::MessageType::DisplayInput);
  EXPECT_EQ(m.payload.size(), 4u + 2 * 37);
  const std::vector<InputEvent> events = UnpackDisplayInput(m);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, InputEvent::Kind::MouseButton);
  EXPECT_EQ(events[0].key, 1);
  EXPECT_EQ(events[0].action, 1);
  EXPECT_EQ(events[0].mods, 4);
  EXPECT_EQ(events[0].x, 10.5);
  EXPECT_EQ(events[0].time, 1234.25);
  EXPECT_EQ(events[1].y, 7.0);
  EXPECT_EQ(events[1].time, 1234.5);
}

TEST(FramePackets, displayInputOutsideItsLimitsIsRejected) {
  EXPECT_EQ(test::ErrorOf<DecodeError>([] { UnpackDisplayInput(PackDisplayInput({})); }),
            "DisplayInput message: event count 0 outside 1..1024");
  const std::vector<InputEvent> many(kMaxDisplayInputEvents + 1, drag(0, 0, 0));
  EXPECT_EQ(test::ErrorOf<DecodeError>([&] { UnpackDisplayInput(PackDisplayInput(many)); }),
            "DisplayInput message: event count 1025 outside 1..1024");
  // A count the payload cannot hold fails before anything is allocated for it.
  net::Message lying = PackDisplayInput({drag(0, 0, 0)});
  lying.payload[0] = std::byte{200};
  EXPECT_EQ(test::ErrorOf<DecodeError>([&] { UnpackDisplayInput(lying); }),
            "DisplayInput message: event count 200 exceeds the payload");
  net::Message badKind = PackDisplayInput({drag(0, 0, 0)});
  badKind.payload[4] = std::byte{9};
  EXPECT_EQ(test::ErrorOf<DecodeError>([&] { UnpackDisplayInput(badKind); }),
            "DisplayInput message: event kind: unknown");
}

TEST(FramePackets, frameInputNamesTheFrameAndTheTimes) {
  const net::Message m = PackFrameInput({1.5, 2.25}, 17);
  EXPECT_EQ(m.type, net::MessageType::FrameInput);
  EXPECT_EQ(m.frame, 17u);
  EXPECT_EQ(UnpackFrameInput(m), (std::vector<double>{1.5, 2.25}));
  const std::vector<double> many(kMaxFrameInputTimes + 1, 0.0);
  EXPECT_EQ(test::ErrorOf<DecodeError>([&] { UnpackFrameInput(PackFrameInput(many, 0)); }),
            "FrameInput message: time count 4097 exceeds 4096");
  net::Message trailing = PackFrameInput({1.0}, 0);
  trailing.payload.push_back(std::byte{0});
  EXPECT_EQ(test::ErrorOf<DecodeError>([&] { UnpackFrameInput(trailing); }),
            "FrameInput message: 1 unexpected bytes at the end");
}

}  // namespace
}  // namespace aura
