// Tiles: the display's assembly and their bytes on the wire.
#include "core/compositing/Tile.h"

#include <gtest/gtest.h>

#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "aura/Error.h"
#include "core/compositing/CpuCompositor.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

TEST(Tile, assemblerPastesFinishedTilesAndCompositesLayersBackToFront) {
  const auto f = Image::Format::RGBA32F;
  std::vector<Tile> tiles;
  Image farther(f, 2, 1), nearer(f, 2, 1), finished(f, 1, 1);
  farther.Set(0, 0, Color(0.0f, 0.0f, 1.0f, 1.0f));
  farther.Set(1, 0, Color(0.0f, 0.0f, 1.0f, 1.0f));
  nearer.Set(0, 0, Color(0.5f, 0.0f, 0.0f, 0.5f));
  finished.Set(0, 0, Color(0.25f, 0.25f, 0.25f, 0.25f));
  tiles.push_back(Tile{Region{0, 1, 2, 1}, nearer, 1});  // sent first, composited last
  tiles.push_back(Tile{Region{0, 1, 2, 1}, farther, 0});
  tiles.push_back(Tile{Region{1, 0, 1, 1}, finished, Tile::kFinalLayer});
  const Image out = AssembleFinalImage(2, 2, f, tiles, CpuCompositor());
  EXPECT_EQ(out.At(0, 0), Color(0.0f));
  EXPECT_EQ(out.At(1, 0), Color(0.25f));
  EXPECT_EQ(out.At(0, 1), Color(0.5f, 0.0f, 0.5f, 1.0f));
  EXPECT_EQ(out.At(1, 1), Color(0.0f, 0.0f, 1.0f, 1.0f));
}

std::string assembleError(const Tile& tile) {
  try {
    AssembleFinalImage(4, 4, Image::Format::RGBA8, std::span(&tile, 1), CpuCompositor());
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Tile, assemblerRejectsTilesThatDoNotFit) {
  EXPECT_EQ(assembleError(Tile{Region{0, 0, 1, 1}, Image(Image::Format::RGBA32F, 1, 1)}),
            "tile 0: format RGBA32F, the frame is RGBA8");
  EXPECT_EQ(assembleError(Tile{Region{0, 0, 2, 1}, Image(Image::Format::RGBA8, 1, 1)}),
            "tile 0: 1x1 pixels for region 2x1+0+0");
  EXPECT_EQ(assembleError(Tile{Region{3, 3, 2, 1}, Image(Image::Format::RGBA8, 2, 1)}),
            "tile 0: region 2x1+3+3 is outside the 4x4 image");
  EXPECT_EQ(assembleError(Tile{Region{0, 0, 1, 1}, Image(Image::Format::RGBA8, 1, 1), -2}),
            "tile 0: layer -2 (expected -1 or a position >= 0)");
}

TEST(Tile, tilesRoundTripThroughBytes) {
  const Tile tile{Region{3, 2, 7, 5}, test::Patterned(Image::Format::RGBA32F, 7, 5, 9), 4};
  ByteWriter w;
  WriteTile(w, tile);
  EXPECT_EQ(w.Size(), 21u + 7 * 5 * 16);
  const auto bytes = w.Take();
  ByteReader r(bytes, "tile");
  const Tile back = ReadTile(r);
  r.ExpectEnd();
  EXPECT_EQ(back.region, tile.region);
  EXPECT_EQ(back.layer, 4);
  ASSERT_EQ(back.pixels.GetFormat(), Image::Format::RGBA32F);
  EXPECT_EQ(std::memcmp(back.pixels.Data(), tile.pixels.Data(), tile.pixels.ByteSize()), 0);
}

TEST(Tile, tileReadingRejectsSizesBeyondTheBytes) {
  ByteWriter w;
  w.Put(std::int32_t(-1));
  for (std::uint32_t v : {0u, 0u, 100000u, 100000u}) w.Put(v);
  w.Put(std::uint8_t(0));
  w.PutBytes(std::vector<std::byte>(12));
  const auto bytes = w.Take();
  ByteReader r(bytes, "tile");
  try {
    ReadTile(r);
    FAIL() << "no error";
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(), "tile: pixels: 100000x100000 RGBA8 pixels need more than the 12 bytes left");
  }
  ByteWriter bad;
  bad.Put(std::int32_t(0));
  for (std::uint32_t v : {0u, 0u, 1u, 1u}) bad.Put(v);
  bad.Put(std::uint8_t(7));
  const auto badBytes = bad.Take();
  ByteReader r2(badBytes, "tile");
  try {
    ReadTile(r2);
    FAIL() << "no error";
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(), "tile: format: unknown value 7");
  }
}

}  // namespace
}  // namespace aura
