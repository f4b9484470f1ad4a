#include "core/compositing/Region.h"

#include <algorithm>
#include <cstring>

#include "aura/Error.h"
#include "core/compositing/ActivePixels.h"

namespace aura {
namespace {

template <class Px>
Region activeBounds(const Image& image, const Region& region) {
  const unsigned w = region.w, h = region.h;
  const auto row = [&](unsigned r) { return rowOf(image, region, r, Px::kBytes); };
  const auto firstIn = [](const std::byte* p, unsigned from, unsigned to) { return skipWhile<Px, false>(p, from, to); };
  const auto lastAfter = [w](const std::byte* p, unsigned after) { return lastActive<Px>(p, after, w); };
  unsigned y0 = 0, x0 = w;
  while (y0 < h && (x0 = firstIn(row(y0), 0, w)) == w) ++y0;
  if (y0 == h) return Region{region.x, region.y, 0, 0};
  unsigned x1 = lastAfter(row(y0), x0);
  unsigned y1 = h - 1;
  for (; y1 > y0; --y1) {
    const unsigned f = firstIn(row(y1), 0, w);
    if (f == w) continue;
    x0 = std::min(x0, f);
    x1 = lastAfter(row(y1), std::max(f, x1));
    break;
  }
  // Rows in between can only widen the bounds: look at their margins.
  for (unsigned y = y0 + 1; y < y1; ++y) {
    const std::byte* p = row(y);
    x0 = firstIn(p, 0, x0);
    x1 = lastAfter(p, x1);
  }
  return Region{region.x + x0, region.y + y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

std::string SizeText(unsigned w, unsigned h) { return std::to_string(w) + "x" + std::to_string(h); }

const char* FormatName(Image::Format format) { return format == Image::Format::RGBA8 ? "RGBA8" : "RGBA32F"; }

void CheckInside(const Image& image, const Region& region, const char* function) {
  AURA_ASSERT(Contains(FullRegion(image), region), std::string(function) + ": region " + region.ToString() +
                                                       " is outside the " +
                                                       SizeText(image.Width(), image.Height()) + " image");
}

void AppendRows(std::vector<std::byte>& bytes, const Image& image, const Region& region) {
  if (region.Empty()) return;
  const std::size_t bpp = image.BytesPerPixel();
  if (region.x == 0 && region.w == image.Width()) {
    const std::byte* p = image.Data() + std::size_t(region.y) * image.Width() * bpp;
    bytes.insert(bytes.end(), p, p + region.Pixels() * bpp);
    return;
  }
  for (unsigned r = 0; r < region.h; ++r) {
    const std::byte* p = image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp;
    bytes.insert(bytes.end(), p, p + std::size_t(region.w) * bpp);
  }
}

std::string Region::ToString() const {
  return SizeText(w, h) + "+" + std::to_string(x) + "+" + std::to_string(y);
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
  CheckInside(image, region, "aura::PackRegion()");
  std::vector<std::byte> bytes;
  bytes.reserve(RegionBytes(region, image.GetFormat()) + spareCapacity);
  AppendRows(bytes, image, region);
  return bytes;
}

void UnpackRegion(std::span<const std::byte> bytes, const Region& region, Image& image) {
  CheckInside(image, region, "aura::UnpackRegion()");
  const std::size_t expected = RegionBytes(region, image.GetFormat());
  AURA_ASSERT(bytes.size() == expected, "aura::UnpackRegion(): " + std::to_string(bytes.size()) +
                                            " bytes for region " + region.ToString() + ", expected " +
                                            std::to_string(expected));
  if (region.Empty()) return;  // the bytes may then be null, which memcpy may not get
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t rowBytes = std::size_t(region.w) * bpp;
  for (unsigned r = 0; r < region.h; ++r)
    std::memcpy(image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp,
                bytes.data() + r * rowBytes, rowBytes);
}

Image CopyRegion(const Image& image, const Region& region) {
  CheckInside(image, region, "aura::CopyRegion()");
  Image out(image.GetFormat(), region.w, region.h);
  if (region.Empty()) return out;  // out.Data() is null
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t rowBytes = std::size_t(region.w) * bpp;
  for (unsigned r = 0; r < region.h; ++r)
    std::memcpy(out.Data() + r * rowBytes,
                image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp, rowBytes);
  return out;
}

void PasteRegion(const Image& pixels, const Region& region, Image& image) {
  AURA_ASSERT(pixels.Width() == region.w && pixels.Height() == region.h && pixels.GetFormat() == image.GetFormat(),
              "aura::PasteRegion(): a " + SizeText(pixels.Width(), pixels.Height()) + " " +
                  FormatName(pixels.GetFormat()) + " image for region " + region.ToString() + " of an " +
                  FormatName(image.GetFormat()) + " image");
  UnpackRegion(std::span(pixels.Data(), pixels.ByteSize()), region, image);
}

Region BoundingUnion(const Region& a, const Region& b) {
  if (a.Empty()) return b;
  if (b.Empty()) return a;
  const unsigned x = std::min(a.x, b.x), y = std::min(a.y, b.y);
  return Region{x, y, std::max(a.x + a.w, b.x + b.w) - x, std::max(a.y + a.h, b.y + b.h) - y};
}

bool Overlaps(const Region& a, const Region& b) {
  return std::uint64_t(a.x) < std::uint64_t(b.x) + b.w && std::uint64_t(b.x) < std::uint64_t(a.x) + a.w &&
         std::uint64_t(a.y) < std::uint64_t(b.y) + b.h && std::uint64_t(b.y) < std::uint64_t(a.y) + a.h;
}

Region ActiveBounds(const Image& image, const Region& region) {
  CheckInside(image, region, "aura::ActiveBounds()");
  return image.GetFormat() == Image::Format::RGBA8 ? activeBounds<Alpha8>(image, region)
                                                   : activeBounds<AlphaF>(image, region);
}

}  // namespace aura
