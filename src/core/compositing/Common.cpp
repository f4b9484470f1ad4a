#include "core/compositing/Common.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "aura/Error.h"

namespace aura {
namespace {

// One premultiplied RGBA8 channel: f + round(b * t / 255), clamped so that
// pixels that are not validly premultiplied (colour > alpha) saturate instead
// of wrapping. 16-bit lanes: b * t + 128 + 254 < 65536, and f + 255 fits a
// signed 16-bit min, which SSE2 has (pminsw); a 32-bit or unsigned min would
// keep GCC from vectorising at -O2.
inline std::uint8_t over8(std::uint8_t f, std::uint8_t b, std::uint16_t t) {
  const auto x = std::uint16_t(b * t + 128);
  const auto scaled = std::uint16_t((x + (x >> 8)) >> 8);
  return std::uint8_t(std::min<std::int16_t>(std::int16_t(f + scaled), 255));
}

inline void pixelFront8(std::uint8_t* __restrict d, const std::uint8_t* __restrict f) {
  const auto t = std::uint16_t(255 - f[3]);
  const std::uint8_t r = over8(f[0], d[0], t), g = over8(f[1], d[1], t), b = over8(f[2], d[2], t),
                     a = over8(f[3], d[3], t);
  d[0] = r, d[1] = g, d[2] = b, d[3] = a;
}

inline void pixelBehind8(std::uint8_t* __restrict d, const std::uint8_t* __restrict k) {
  const auto t = std::uint16_t(255 - d[3]);
  const std::uint8_t r = over8(d[0], k[0], t), g = over8(d[1], k[1], t), b = over8(d[2], k[2], t),
                     a = over8(d[3], k[3], t);
  d[0] = r, d[1] = g, d[2] = b, d[3] = a;
}

// GCC's -O2 cost model ("very cheap") vectorises a loop only if no scalar
// epilogue is needed, so the bulk runs over a multiple of 16 pixels and the
// rest goes through a second loop with the same per-pixel code.
constexpr std::size_t kBlock = 16;

void front8(std::uint8_t* __restrict dst, const std::uint8_t* __restrict front, std::size_t n) {
  const std::size_t bulk = n & ~(kBlock - 1);
  for (std::size_t i = 0; i < bulk; ++i) pixelFront8(dst + 4 * i, front + 4 * i);
  for (std::size_t i = bulk; i < n; ++i) pixelFront8(dst + 4 * i, front + 4 * i);
}

void behind8(std::uint8_t* __restrict dst, const std::uint8_t* __restrict back, std::size_t n) {
  const std::size_t bulk = n & ~(kBlock - 1);
  for (std::size_t i = 0; i < bulk; ++i) pixelBehind8(dst + 4 * i, back + 4 * i);
  for (std::size_t i = bulk; i < n; ++i) pixelBehind8(dst + 4 * i, back + 4 * i);
}

// A pixel is one 4-float vector; GCC vectorises these at -O2 as they stand.
void frontF(float* __restrict dst, const float* __restrict front, std::size_t n) {
  for (std::size_t i = 0; i < 4 * n; i += 4) {
    const float t = 1.0f - front[i + 3];
    for (std::size_t c = 0; c < 4; ++c) dst[i + c] = front[i + c] + dst[i + c] * t;
  }
}

void behindF(float* __restrict dst, const float* __restrict back, std::size_t n) {
  for (std::size_t i = 0; i < 4 * n; i += 4) {
    const float t = 1.0f - dst[i + 3];
    for (std::size_t c = 0; c < 4; ++c) dst[i + c] = dst[i + c] + back[i + c] * t;
  }
}

// Thesis eq. 4.4 on straight colours, giving a straight result again (divided
// by the new alpha) so that the next step can apply it once more.
inline void straight(const float* f, const float* b, float* out) {
  const float af = f[3];
  const float wb = b[3] * (1.0f - af);
  const float a = af + wb;
  for (int c = 0; c < 3; ++c) out[c] = a > 0.0f ? (af * f[c] + wb * b[c]) / a : 0.0f;
  out[3] = a;
}

void straightF(float* dst, const float* other, std::size_t n, bool otherInFront) {
  for (std::size_t i = 0; i < 4 * n; i += 4) {
    float out[4];
    if (otherInFront)
      straight(other + i, dst + i, out);
    else
      straight(dst + i, other + i, out);
    std::memcpy(dst + i, out, sizeof out);
  }
}

void straight8(std::uint8_t* dst, const std::uint8_t* other, std::size_t n, bool otherInFront) {
  for (std::size_t i = 0; i < 4 * n; i += 4) {
    float d[4], o[4], out[4];
    for (int c = 0; c < 4; ++c) {
      d[c] = float(dst[i + c]) / 255.0f;
      o[c] = float(other[i + c]) / 255.0f;
    }
    if (otherInFront)
      straight(o, d, out);
    else
      straight(d, o, out);
    for (int c = 0; c < 4; ++c) dst[i + c] = std::uint8_t(std::lround(std::clamp(out[c], 0.0f, 1.0f) * 255.0f));
  }
}

std::uint8_t* u8(std::byte* p) { return reinterpret_cast<std::uint8_t*>(p); }
const std::uint8_t* u8(const std::byte* p) { return reinterpret_cast<const std::uint8_t*>(p); }
float* f32(std::byte* p) { return reinterpret_cast<float*>(p); }
const float* f32(const std::byte* p) { return reinterpret_cast<const float*>(p); }

using RowKernel = void (*)(std::byte* dst, const std::byte* incoming, std::size_t pixels);

RowKernel rowKernel(Image::Format format, AlphaMode mode, Side side) {
  const bool front = side == Side::Front;
  if (format == Image::Format::RGBA8) {
    if (mode == AlphaMode::Straight) {
      if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { straight8(u8(d), u8(s), n, true); };
      return [](std::byte* d, const std::byte* s, std::size_t n) { straight8(u8(d), u8(s), n, false); };
    }
    if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { front8(u8(d), u8(s), n); };
    return [](std::byte* d, const std::byte* s, std::size_t n) { behind8(u8(d), u8(s), n); };
  }
  if (mode == AlphaMode::Straight) {
    if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { straightF(f32(d), f32(s), n, true); };
    return [](std::byte* d, const std::byte* s, std::size_t n) { straightF(f32(d), f32(s), n, false); };
  }
  if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { frontF(f32(d), f32(s), n); };
  return [](std::byte* d, const std::byte* s, std::size_t n) { behindF(f32(d), f32(s), n); };
}

std::string sizeText(unsigned w, unsigned h) { return std::to_string(w) + "x" + std::to_string(h); }

const char* formatName(Image::Format format) { return format == Image::Format::RGBA8 ? "RGBA8" : "RGBA32F"; }

void checkInside(const Image& image, const Region& region, const char* function) {
  AURA_ASSERT(Contains(FullRegion(image), region), std::string(function) + ": region " + region.ToString() +
                                                       " is outside the " +
                                                       sizeText(image.Width(), image.Height()) + " image");
}

}  // namespace

std::string Region::ToString() const {
  return sizeText(w, h) + "+" + std::to_string(x) + "+" + std::to_string(y);
}

Region FullRegion(const Image& image) { return Region{0, 0, image.Width(), image.Height()}; }

bool Contains(const Region& outer, const Region& inner) {
  // 64-bit sums: x + w must not wrap around for a hostile region.
  return inner.x >= outer.x && inner.y >= outer.y &&
         std::uint64_t(inner.x) + inner.w <= std::uint64_t(outer.x) + outer.w &&
         std::uint64_t(inner.y) + inner.h <= std::uint64_t(outer.y) + outer.h;
}

std::size_t BytesPerPixel(Image::Format format) { return format == Image::Format::RGBA8 ? 4 : 16; }

std::size_t RegionBytes(const Region& region, Image::Format format) {
  return region.Pixels() * BytesPerPixel(format);
}

Region StripRegion(unsigned k, unsigned n, unsigned width, unsigned height) {
  AURA_ASSERT(k < n, "aura::StripRegion(): strip " + std::to_string(k) + " of " + std::to_string(n));
  const auto row = [&](unsigned i) { return unsigned(std::uint64_t(i) * height / n); };
  return Region{0, row(k), width, row(k + 1) - row(k)};
}

std::vector<std::byte> PackRegion(const Image& image, const Region& region, std::size_t spareCapacity) {
  checkInside(image, region, "aura::PackRegion()");
  const std::size_t bpp = image.BytesPerPixel();
  std::vector<std::byte> bytes;
  bytes.reserve(RegionBytes(region, image.GetFormat()) + spareCapacity);
  if (region.Empty()) return bytes;
  if (region.x == 0 && region.w == image.Width()) {  // whole rows: one block
    const std::byte* p = image.Data() + std::size_t(region.y) * image.Width() * bpp;
    bytes.insert(bytes.end(), p, p + region.Pixels() * bpp);
    return bytes;
  }
  for (unsigned r = 0; r < region.h; ++r) {
    const std::byte* p = image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp;
    bytes.insert(bytes.end(), p, p + std::size_t(region.w) * bpp);
  }
  return bytes;
}

void UnpackRegion(std::span<const std::byte> bytes, const Region& region, Image& image) {
  checkInside(image, region, "aura::UnpackRegion()");
  const std::size_t expected = RegionBytes(region, image.GetFormat());
  AURA_ASSERT(bytes.size() == expected, "aura::UnpackRegion(): " + std::to_string(bytes.size()) +
                                            " bytes for region " + region.ToString() + ", expected " +
                                            std::to_string(expected));
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t rowBytes = std::size_t(region.w) * bpp;
  for (unsigned r = 0; r < region.h; ++r)
    std::memcpy(image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp,
                bytes.data() + r * rowBytes, rowBytes);
}

Image CopyRegion(const Image& image, const Region& region) {
  checkInside(image, region, "aura::CopyRegion()");
  Image out(image.GetFormat(), region.w, region.h);
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t rowBytes = std::size_t(region.w) * bpp;
  for (unsigned r = 0; r < region.h; ++r)
    std::memcpy(out.Data() + r * rowBytes,
                image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp, rowBytes);
  return out;
}

void PasteRegion(const Image& pixels, const Region& region, Image& image) {
  AURA_ASSERT(pixels.Width() == region.w && pixels.Height() == region.h && pixels.GetFormat() == image.GetFormat(),
              "aura::PasteRegion(): a " + sizeText(pixels.Width(), pixels.Height()) + " " +
                  formatName(pixels.GetFormat()) + " image for region " + region.ToString() + " of an " +
                  formatName(image.GetFormat()) + " image");
  UnpackRegion(std::span(pixels.Data(), pixels.ByteSize()), region, image);
}

void OverFront(std::uint8_t* dst, const std::uint8_t* front, std::size_t pixels) { front8(dst, front, pixels); }
void OverBehind(std::uint8_t* dst, const std::uint8_t* back, std::size_t pixels) { behind8(dst, back, pixels); }
void OverFront(float* dst, const float* front, std::size_t pixels) { frontF(dst, front, pixels); }
void OverBehind(float* dst, const float* back, std::size_t pixels) { behindF(dst, back, pixels); }
void OverFrontStraight(std::uint8_t* dst, const std::uint8_t* front, std::size_t pixels) {
  straight8(dst, front, pixels, true);
}
void OverBehindStraight(std::uint8_t* dst, const std::uint8_t* back, std::size_t pixels) {
  straight8(dst, back, pixels, false);
}
void OverFrontStraight(float* dst, const float* front, std::size_t pixels) { straightF(dst, front, pixels, true); }
void OverBehindStraight(float* dst, const float* back, std::size_t pixels) { straightF(dst, back, pixels, false); }

void Compositor::Over(Image& image, const Region& region, std::span<const std::byte> incoming, Side side) const {
  checkInside(image, region, "aura::Compositor::Over()");
  const std::size_t expected = RegionBytes(region, image.GetFormat());
  AURA_ASSERT(incoming.size() == expected, "aura::Compositor::Over(): " + std::to_string(incoming.size()) +
                                               " bytes for region " + region.ToString() + ", expected " +
                                               std::to_string(expected));
  if (region.Empty()) return;
  doOver(image, region, incoming.data(), side);
}

void CpuCompositor::doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const {
  const RowKernel kernel = rowKernel(image.GetFormat(), mode_, side);
  const std::size_t bpp = image.BytesPerPixel();
  const bool wholeRows = region.x == 0 && region.w == image.Width();
  const unsigned rows = wholeRows ? 1 : region.h;
  const std::size_t rowPixels = wholeRows ? region.Pixels() : region.w;
  for (unsigned r = 0; r < rows; ++r)
    kernel(image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp,
           incoming + r * rowPixels * bpp, rowPixels);
}

Image AssembleFinalImage(unsigned width, unsigned height, Image::Format format, std::span<const Tile> tiles,
                         const Compositor& compositor) {
  Image out(format, width, height);
  const Region frame = FullRegion(out);
  std::vector<std::size_t> layered;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const Tile& t = tiles[i];
    const std::string which = "tile " + std::to_string(i) + ": ";
    if (t.pixels.GetFormat() != format)
      throw DecodeError(which + "format " + formatName(t.pixels.GetFormat()) + ", the frame is " + formatName(format));
    if (t.pixels.Width() != t.region.w || t.pixels.Height() != t.region.h)
      throw DecodeError(which + sizeText(t.pixels.Width(), t.pixels.Height()) + " pixels for region " +
                        t.region.ToString());
    if (!Contains(frame, t.region))
      throw DecodeError(which + "region " + t.region.ToString() + " is outside the " + sizeText(width, height) +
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
  w.Put(std::uint8_t(tile.pixels.GetFormat()));
  w.PutBytes(std::span(tile.pixels.Data(), tile.pixels.ByteSize()));
}

Tile ReadTile(ByteReader& r) {
  Tile tile;
  tile.layer = r.Get<std::int32_t>("layer");
  tile.region.x = r.Get<std::uint32_t>("x");
  tile.region.y = r.Get<std::uint32_t>("y");
  tile.region.w = r.Get<std::uint32_t>("w");
  tile.region.h = r.Get<std::uint32_t>("h");
  const auto format = r.Get<std::uint8_t>("format");
  if (format > std::uint8_t(Image::Format::RGBA32F)) r.Fail("format: unknown value " + std::to_string(format));
  const auto f = Image::Format(format);
  // Checked before allocating, so a hostile size cannot make us allocate.
  const std::size_t bpp = BytesPerPixel(f);
  if (tile.region.Pixels() > r.Remaining() / bpp)
    r.Fail("pixels: " + sizeText(tile.region.w, tile.region.h) + " " + formatName(f) + " pixels need more than the " +
           std::to_string(r.Remaining()) + " bytes left");
  tile.pixels = Image(f, tile.region.w, tile.region.h);
  const auto bytes = r.GetBytes(tile.pixels.ByteSize(), "pixels");
  if (!bytes.empty()) std::memcpy(tile.pixels.Data(), bytes.data(), bytes.size());
  return tile;
}

}  // namespace aura
