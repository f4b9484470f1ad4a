// The tiles a rank sends to the display, their bytes on the wire, and the
// display's assembly of them into the final image.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "aura/Image.h"
#include "core/base/Bytes.h"
#include "core/compositing/Region.h"

namespace aura {

class Compositor;

// A piece of what a rank sends to the display: finished pixels of the final
// image (layer kFinalLayer), or a partial image at a position of the
// visibility order that the display composites (normal mode).
struct Tile {
  static constexpr int kFinalLayer = -1;
  Region region;       // where the pixels go in the final image
  Image pixels;        // region.w x region.h, the frame's format
  int layer = kFinalLayer;  // kFinalLayer, or the position in the visibility order (0: farthest)
  // Empty, or one window depth in [0, 1] per pixel, rows as the pixels'
  // (stencil mode: the display keeps the nearest surface per pixel).
  std::vector<float> depth{};
};

// The display's side: a width x height image, transparent black, into which
// the finished tiles are copied, then the layered tiles are composited back
// to front (ascending layer, nearer ones in front). DecodeError naming the
// tile's index if a tile has another format, a pixel size that does not
// match its region, a region outside the image or a layer below -1.
Image AssembleFinalImage(unsigned width, unsigned height, Image::Format format, std::span<const Tile> tiles,
                         const Compositor& compositor);

// A tile on the wire: i32 layer, u32 x, y, w, h, u8 format (0 RGBA8, 1
// RGBA32F; bit 7 set: a depth plane follows), then the packed pixels, then
// with bit 7 one f32 depth per pixel. Tiles without depth are encoded as
// before the flag existed. ReadTile throws DecodeError, also for a depth
// that is not in [0, 1]; WriteTile a UsageError for a depth plane of the
// wrong size.
void WriteTile(ByteWriter& w, const Tile& tile);
Tile ReadTile(ByteReader& r);
inline constexpr std::size_t kTileHeaderBytes = 21;  // i32 layer, 4 x u32 region, u8 format
std::size_t TileWireBytes(const Tile& tile);         // all it writes

}  // namespace aura
