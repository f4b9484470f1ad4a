#include "core/compositing/Tile.h"

#include <algorithm>
#include <string>

#include "aura/Error.h"
#include "core/compositing/Compositor.h"

namespace aura {
namespace {

// Bit 7 of a tile's format byte: a depth plane follows the pixels.
constexpr std::uint8_t kTileDepthFlag = 0x80;

}  // namespace

Image AssembleFinalImage(unsigned width, unsigned height, Image::Format format, std::span<const Tile> tiles,
                         const Compositor& compositor) {
  Image out(format, width, height);
  const Region frame = FullRegion(out);
  std::vector<std::size_t> layered;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const Tile& t = tiles[i];
    const std::string which = "tile " + std::to_string(i) + ": ";
    if (t.pixels.GetFormat() != format)
      throw DecodeError(which + "format " + FormatName(t.pixels.GetFormat()) + ", the frame is " + FormatName(format));
    if (t.pixels.Width() != t.region.w || t.pixels.Height() != t.region.h)
      throw DecodeError(which + SizeText(t.pixels.Width(), t.pixels.Height()) + " pixels for region " +
                        t.region.ToString());
    if (!Contains(frame, t.region))
      throw DecodeError(which + "region " + t.region.ToString() + " is outside the " + SizeText(width, height) +
                        " image");
    if (t.layer < Tile::kFinalLayer)
      throw DecodeError(which + "layer " + std::to_string(t.layer) + " (expected -1 or a position >= 0)");
    if (t.layer == Tile::kFinalLayer)
      PasteRegion(t.pixels, t.region, out);
    else
      layered.push_back(i);
  }
  std::stable_sort(layered.begin(), layered.end(),
                   [&](std::size_t a, std::size_t b) { return tiles[a].layer < tiles[b].layer; });
  for (const std::size_t i : layered)
    compositor.Over(out, tiles[i].region, std::span(tiles[i].pixels.Data(), tiles[i].pixels.ByteSize()),
                    Side::Front);
  return out;
}

void WriteTile(ByteWriter& w, const Tile& tile) {
  w.Put(std::int32_t(tile.layer));
  w.Put(std::uint32_t(tile.region.x));
  w.Put(std::uint32_t(tile.region.y));
  w.Put(std::uint32_t(tile.region.w));
  w.Put(std::uint32_t(tile.region.h));
  const bool depth = !tile.depth.empty();
  AURA_ASSERT(!depth || tile.depth.size() == tile.region.Pixels(),
              "aura::WriteTile(): " + std::to_string(tile.depth.size()) + " depths for region " +
                  tile.region.ToString());
  w.Put(std::uint8_t(std::uint8_t(tile.pixels.GetFormat()) | (depth ? kTileDepthFlag : 0)));
  w.PutBytes(std::span(tile.pixels.Data(), tile.pixels.ByteSize()));
  if (depth) w.PutArray(tile.depth.data(), tile.depth.size());
}

std::size_t TileWireBytes(const Tile& tile) {
  return kTileHeaderBytes + tile.pixels.ByteSize() + tile.depth.size() * sizeof(float);
}

Tile ReadTile(ByteReader& r) {
  Tile tile;
  tile.layer = r.Get<std::int32_t>("layer");
  tile.region.x = r.Get<std::uint32_t>("x");
  tile.region.y = r.Get<std::uint32_t>("y");
  tile.region.w = r.Get<std::uint32_t>("w");
  tile.region.h = r.Get<std::uint32_t>("h");
  const auto byte = r.Get<std::uint8_t>("format");
  const bool depth = (byte & kTileDepthFlag) != 0;
  const auto format = std::uint8_t(byte & ~kTileDepthFlag);
  if (format > std::uint8_t(Image::Format::RGBA32F)) r.Fail("format: unknown value " + std::to_string(byte));
  const auto f = Image::Format(format);
  // Checked before allocating, so a hostile size cannot make us allocate.
  const std::size_t bpp = BytesPerPixel(f) + (depth ? sizeof(float) : 0);
  if (tile.region.Pixels() > r.Remaining() / bpp)
    r.Fail("pixels: " + SizeText(tile.region.w, tile.region.h) + " " + FormatName(f) + (depth ? "+depth" : "") +
           " pixels need more than the " + std::to_string(r.Remaining()) + " bytes left");
  // Straight from the message: no zero fill first (the display's and the gather's hot path).
  tile.pixels = Image(f, tile.region.w, tile.region.h,
                      r.GetBytes(std::size_t(tile.region.Pixels()) * BytesPerPixel(f), "pixels"));
  if (depth) {
    tile.depth.resize(tile.region.Pixels());
    r.GetArray(tile.depth.data(), tile.depth.size(), "depth");
    for (std::size_t i = 0; i < tile.depth.size(); ++i)
      // Negated so that NaN fails too.
      if (!(tile.depth[i] >= 0.0f && tile.depth[i] <= 1.0f))
        r.Fail("depth: pixel " + std::to_string(i) + " is " + std::to_string(tile.depth[i]) +
               " (expected a window depth in [0, 1])");
  }
  return tile;
}

}  // namespace aura
