// The sparse decoders (dense, rect and rle forms of Sparse.h, optionally
// inside an LZ4 block) on any bytes, for a region of a 16x16 image. The
// first byte: format (bit 0), LZ4 (bit 1), side (bit 2), the form to encode
// again (bits 3-4); the next four: the region's x, y, w, h; the rest: the
// encoding. PasteEncoded and OverEncoded agree on what they accept (the
// same error text) and on the bounds they return, which lie in the region;
// a refused encoding writes no pixel, an accepted one none outside its
// bounds. What was pasted encodes again in each form to no more than the
// dense bytes and pastes back to the same active pixels; an LZ4 block
// inflates to at most the bound asked and compresses back.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "aura/Error.h"
#include "core/base/Bytes.h"
#include "core/base/Lz4.h"
#include "core/compositing/CpuCompositor.h"
#include "core/compositing/Sparse.h"

namespace {

using namespace aura;

void check(bool ok) {
  if (!ok) std::abort();
}

constexpr unsigned kSide = 16;

// Every other pixel transparent, the rest opaque grey of their index.
Image pattern(Image::Format format) {
  Image image(format, kSide, kSide);
  for (unsigned y = 0; y < kSide; ++y)
    for (unsigned x = 0; x < kSide; ++x)
      if ((x + y) % 2) image.Set(x, y, Color(float(x + kSide * y) / 512.0f, 0.25f, 0.5f, 1.0f));
  return image;
}

const std::byte* pixel(const Image& image, unsigned x, unsigned y) {
  return image.Data() + (std::size_t(y) * image.Width() + x) * image.BytesPerPixel();
}

bool samePixel(const Image& a, const Image& b, unsigned x, unsigned y) {
  return std::memcmp(pixel(a, x, y), pixel(b, x, y), a.BytesPerPixel()) == 0;
}

bool inside(const Region& r, unsigned x, unsigned y) { return x >= r.x && x < r.x + r.w && y >= r.y && y < r.y + r.h; }

// Pixels outside `bounds` are as in `before`.
void checkOutside(const Image& before, const Image& after, const Region& bounds) {
  for (unsigned y = 0; y < kSide; ++y)
    for (unsigned x = 0; x < kSide; ++x)
      if (!inside(bounds, x, y)) check(samePixel(before, after, x, y));
}

bool active(const Image& image, unsigned x, unsigned y) {
  std::uint32_t alpha;
  const std::size_t at = image.GetFormat() == Image::Format::RGBA8 ? 0 : 12;
  std::memcpy(&alpha, pixel(image, x, y) + at, 4);
  return image.GetFormat() == Image::Format::RGBA8 ? (alpha >> 24) != 0 : (alpha & 0x7FFFFFFFu) != 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  const auto format = data[0] & 1 ? Image::Format::RGBA32F : Image::Format::RGBA8;
  const Side side = data[0] & 4 ? Side::Behind : Side::Front;
  const Sparse again = Sparse((data[0] >> 3) % 3);
  Region region;
  region.x = data[1] % kSide;
  region.y = data[2] % kSide;
  region.w = data[3] % (kSide + 1 - region.x);
  region.h = data[4] % (kSide + 1 - region.y);
  std::vector<std::byte> encoded(reinterpret_cast<const std::byte*>(data + 5),
                                 reinterpret_cast<const std::byte*>(data + size));
  if (data[0] & 2) {
    const std::size_t bound = kSparseHeaderBytes + kSparseRectBytes + RegionBytes(region, format);
    try {
      encoded = Lz4Decompress(encoded, bound, "fuzz");
    } catch (const DecodeError& e) {
      check(std::string(e.what()).starts_with("fuzz: "));
      return 0;
    }
    check(encoded.size() <= bound);
    check(Lz4Decompress(Lz4Compress(encoded), bound, "fuzz") == encoded);
  }

  const Image before = pattern(format);
  Image pasted = before, blended = before;
  std::string pasteError, overError;
  Region bounds, overBounds;
  try {
    bounds = PasteEncoded(encoded, region, pasted);
  } catch (const DecodeError& e) {
    pasteError = e.what();
  }
  try {
    overBounds = CpuCompositor().OverEncoded(blended, region, encoded, side);
  } catch (const DecodeError& e) {
    overError = e.what();
  }
  check(pasteError == overError);
  if (!pasteError.empty()) {
    check(pasteError.starts_with("sparse region " + region.ToString()));
    checkOutside(before, pasted, Region{});
    checkOutside(before, blended, Region{});
    return 0;
  }
  check(bounds == overBounds && Contains(region, bounds));
  checkOutside(before, pasted, bounds);
  checkOutside(before, blended, bounds);

  const auto reencoded = EncodeRegion(pasted, region, again);
  check(reencoded.size() <= kSparseHeaderBytes + RegionBytes(region, format));
  Image back(format, kSide, kSide);
  const Region backBounds = PasteEncoded(reencoded, region, back);
  check(Contains(region, backBounds));
  for (unsigned y = region.y; y < region.y + region.h; ++y)
    for (unsigned x = region.x; x < region.x + region.w; ++x)
      if (active(pasted, x, y)) check(samePixel(pasted, back, x, y));
  return 0;
}
