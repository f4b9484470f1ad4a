// Pixel code shared by the compositing strategies: the `over` kernels on
// premultiplied (thesis eq. 4.1) and straight (eq. 4.4) RGBA pixels, image
// regions and their packing to bytes, tiles of the final image, and the
// CPU Compositor. docs/compositing/common.md has the rounding rules and
// their error bounds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "aura/Image.h"
#include "core/Bytes.h"

namespace aura {

// A rectangle of pixels, in storage coordinates of an Image: x counts
// columns from the left, y counts rows as stored (bottom-up, see Image).
struct Region {
  unsigned x = 0, y = 0, w = 0, h = 0;

  std::size_t Pixels() const { return std::size_t(w) * h; }
  bool Empty() const { return w == 0 || h == 0; }
  std::string ToString() const;  // "WxH+X+Y", e.g. "64x24+0+24"
  friend bool operator==(const Region&, const Region&) = default;
};

Region FullRegion(const Image& image);
bool Contains(const Region& outer, const Region& inner);  // an empty inner inside the bounds counts
std::size_t BytesPerPixel(Image::Format format);          // 4 (RGBA8) or 16 (RGBA32F)
std::size_t RegionBytes(const Region& region, Image::Format format);

// Strip k of n of a width x height image: all columns, rows
// [k*height/n, (k+1)*height/n). The n strips partition the image; some are
// empty when height < n.
Region StripRegion(unsigned k, unsigned n, unsigned width, unsigned height);

// The pixels of `region` as packed rows (row after row, no padding).
// `spareCapacity` extra bytes are reserved so a sender can append a trailer
// without a copy (Communicator.h: kSendSpare). UsageError if the region is
// not inside the image.
std::vector<std::byte> PackRegion(const Image& image, const Region& region, std::size_t spareCapacity = 0);
// Writes packed rows back into `region` of `image`. UsageError if the region
// is not inside the image or `bytes` is not RegionBytes() long.
void UnpackRegion(std::span<const std::byte> bytes, const Region& region, Image& image);
Image CopyRegion(const Image& image, const Region& region);       // a region.w x region.h image
void PasteRegion(const Image& pixels, const Region& region, Image& image);  // pixels is region-sized

// --- over kernels --------------------------------------------------------
// Each works on `pixels` RGBA pixels, contiguous; the two pointers must not
// overlap. "Front" composites an image in front of dst (dst = front over dst);
// "Behind" composites one behind dst (dst = dst over back).
//
// Premultiplied, RGBA8: out = min(255, f + MulDiv255(b, 255 - f.alpha)) per
// channel: exact integer arithmetic, each result within 0.5/255 of the real
// value, the same for every split of the span (vectorised by GCC at -O2).
void OverFront(std::uint8_t* dst, const std::uint8_t* front, std::size_t pixels);
void OverBehind(std::uint8_t* dst, const std::uint8_t* back, std::size_t pixels);
// Premultiplied, float: out = f + b * (1 - f.alpha), in this order of
// operations (no contraction), so results are bitwise reproducible.
void OverFront(float* dst, const float* front, std::size_t pixels);
void OverBehind(float* dst, const float* back, std::size_t pixels);
// Straight (non-premultiplied) alpha, thesis eq. 4.4: alpha = af + ab(1-af),
// colour = (af cf + ab cb (1-af)) / alpha (0 where alpha is 0). Computed in
// float; RGBA8 results are rounded to nearest. Not vectorised (a divide per
// pixel): the premultiplied path is the fast one, as the thesis argues.
void OverFrontStraight(std::uint8_t* dst, const std::uint8_t* front, std::size_t pixels);
void OverBehindStraight(std::uint8_t* dst, const std::uint8_t* back, std::size_t pixels);
void OverFrontStraight(float* dst, const float* front, std::size_t pixels);
void OverBehindStraight(float* dst, const float* back, std::size_t pixels);

// round(a * b / 255) for a, b in [0, 255], exactly (ties cannot occur).
inline std::uint8_t MulDiv255(unsigned a, unsigned b) {
  const unsigned x = a * b + 128u;
  return std::uint8_t((x + (x >> 8)) >> 8);
}

// --- the Compositor ------------------------------------------------------
enum class AlphaMode : std::uint8_t { Premultiplied, Straight };
// Where incoming pixels lie relative to the pixels already in the image.
enum class Side : std::uint8_t { Front, Behind };

// Blends packed pixels into a region of an image: one call per region, so a
// GL implementation (glDrawPixels with blending) can replace the CPU one.
class Compositor {
 public:
  virtual ~Compositor() = default;
  // image[region] = incoming over image[region] (Front) or image[region] over
  // incoming (Behind). `incoming` holds the region's packed rows in the
  // image's format. UsageError if the region is outside the image or
  // `incoming` has the wrong size.
  void Over(Image& image, const Region& region, std::span<const std::byte> incoming, Side side) const;

 private:
  virtual void doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const = 0;
};

// The vectorised CPU kernels above, row by row (one call for full-width
// regions).
class CpuCompositor final : public Compositor {
 public:
  explicit CpuCompositor(AlphaMode mode = AlphaMode::Premultiplied) : mode_(mode) {}
  AlphaMode Mode() const { return mode_; }

 private:
  void doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const override;
  AlphaMode mode_;
};

// --- tiles and the display -----------------------------------------------
// A piece of what a rank sends to the display: finished pixels of the final
// image (layer kFinalLayer), or a partial image at a position of the
// visibility order that the display composites (normal mode).
struct Tile {
  static constexpr int kFinalLayer = -1;
  Region region;       // where the pixels go in the final image
  Image pixels;        // region.w x region.h, the frame's format
  int layer = kFinalLayer;  // kFinalLayer, or the position in the visibility order (0: farthest)
};

// The display's side: a width x height image, transparent black, into which
// the finished tiles are copied, then the layered tiles are composited back
// to front (ascending layer, nearer ones in front). DecodeError naming the
// tile's index if a tile has another format, a pixel size that does not
// match its region, a region outside the image or a layer below -1.
Image AssembleFinalImage(unsigned width, unsigned height, Image::Format format, std::span<const Tile> tiles,
                         const Compositor& compositor);

// A tile on the wire: i32 layer, u32 x, y, w, h, u8 format (0 RGBA8, 1
// RGBA32F), then the packed pixels. ReadTile throws DecodeError.
void WriteTile(ByteWriter& w, const Tile& tile);
Tile ReadTile(ByteReader& r);

}  // namespace aura
