// Rectangles of an image's pixels: their geometry, their packing to bytes
// (row after row, no padding) and the bounding rectangle of the pixels that
// are not transparent (sparse images, docs/compositing/sparse.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "aura/Image.h"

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
const char* FormatName(Image::Format format);             // "RGBA8" or "RGBA32F"
std::string SizeText(unsigned width, unsigned height);    // "7x5"
// UsageError "<function>: region 3x1+5+0 is outside the 7x5 image" unless
// `region` lies inside `image`.
void CheckInside(const Image& image, const Region& region, const char* function);

Region BoundingUnion(const Region& a, const Region& b);  // the smallest rectangle holding both; either may be empty
bool Overlaps(const Region& a, const Region& b);         // they share a pixel (false if either is empty)

// Strip k of n of a width x height image: all columns, rows
// [k*height/n, (k+1)*height/n). The n strips partition the image; some are
// empty when height < n.
Region StripRegion(unsigned k, unsigned n, unsigned width, unsigned height);

// The pixels of `region` as packed rows (row after row, no padding).
// `spareCapacity` extra bytes are reserved so a sender can append a trailer
// without a copy (Communicator.h: kSendSpare). UsageError if the region is
// not inside the image.
std::vector<std::byte> PackRegion(const Image& image, const Region& region, std::size_t spareCapacity = 0);
// Appends them to `bytes` (one block copy for whole rows); the region must
// be inside the image.
void AppendRows(std::vector<std::byte>& bytes, const Image& image, const Region& region);
// Writes packed rows back into `region` of `image`. UsageError if the region
// is not inside the image or `bytes` is not RegionBytes() long.
void UnpackRegion(std::span<const std::byte> bytes, const Region& region, Image& image);
Image CopyRegion(const Image& image, const Region& region);       // a region.w x region.h image
void PasteRegion(const Image& pixels, const Region& region, Image& image);  // pixels is region-sized

// The bounding rectangle, in image coordinates, of the pixels of `region`
// with alpha != 0; empty, at the region's origin, if there are none. Reads
// each pixel at most once, and of the rows between the first and the last
// active one only the margins outside the bounds found so far.
Region ActiveBounds(const Image& image, const Region& region);

}  // namespace aura
