#include "core/compositing/Common.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "aura/Error.h"
#include "core/compositing/ActivePixels.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {
namespace {

std::uint8_t* u8(std::byte* p) { return reinterpret_cast<std::uint8_t*>(p); }
const std::uint8_t* u8(const std::byte* p) { return reinterpret_cast<const std::uint8_t*>(p); }
float* f32(std::byte* p) { return reinterpret_cast<float*>(p); }
const float* f32(const std::byte* p) { return reinterpret_cast<const float*>(p); }

using RowKernel = void (*)(std::byte* dst, const std::byte* incoming, std::size_t pixels);

RowKernel rowKernel(Image::Format format, AlphaMode mode, Side side) {
  const bool front = side == Side::Front;
  if (format == Image::Format::RGBA8) {
    if (mode == AlphaMode::Straight) {
      if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { OverFrontStraight(u8(d), u8(s), n); };
      return [](std::byte* d, const std::byte* s, std::size_t n) { OverBehindStraight(u8(d), u8(s), n); };
    }
    if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { OverFront(u8(d), u8(s), n); };
    return [](std::byte* d, const std::byte* s, std::size_t n) { OverBehind(u8(d), u8(s), n); };
  }
  if (mode == AlphaMode::Straight) {
    if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { OverFrontStraight(f32(d), f32(s), n); };
    return [](std::byte* d, const std::byte* s, std::size_t n) { OverBehindStraight(f32(d), f32(s), n); };
  }
  if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { OverFront(f32(d), f32(s), n); };
  return [](std::byte* d, const std::byte* s, std::size_t n) { OverBehind(f32(d), f32(s), n); };
}

}  // namespace

void Compositor::Over(Image& image, const Region& region, std::span<const std::byte> incoming, Side side) const {
  CheckInside(image, region, "aura::Compositor::Over()");
  const std::size_t expected = RegionBytes(region, image.GetFormat());
  AURA_ASSERT(incoming.size() == expected, "aura::Compositor::Over(): " + std::to_string(incoming.size()) +
                                               " bytes for region " + region.ToString() + ", expected " +
                                               std::to_string(expected));
  if (region.Empty()) return;
  const PerfScope scope(monitor_, "compose");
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

// --- sparse images -----------------------------------------------------------

namespace {

constexpr std::uint8_t kDenseMode = 0, kRectMode = 1, kRleMode = 2;

void putCounts(std::byte* at, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t counts[2] = {a, b};
  std::memcpy(at, counts, sizeof counts);
}

// Appends `region`'s runs to `out` in one pass; false as soon as `out` would
// grow past `limit` bytes (the dense form is smaller then).
template <class Px>
bool appendRuns(std::vector<std::byte>& out, const Image& image, const Region& region, std::size_t limit) {
  constexpr std::size_t bpp = Px::kBytes;
  constexpr std::size_t kClosed = ~std::size_t(0);
  const unsigned w = region.w;
  std::uint32_t transparent = 0, active = 0;
  std::size_t open = kClosed;  // where the open run's counts go
  for (unsigned r = 0; r < region.h; ++r) {
    const std::byte* p = rowOf(image, region, r, bpp);
    unsigned x = 0;
    while (x < w) {
      if (open == kClosed) {
        const unsigned start = x;
        x = skipWhile<Px, false>(p, x, w);
        transparent += x - start;
        if (x == w) break;
        if (out.size() + kSparseRunBytes > limit) return false;
        open = out.size();
        out.resize(open + kSparseRunBytes);
        active = 0;
      }
      const unsigned start = x;
      x = skipWhile<Px, true>(p, x, w);
      if (out.size() + (x - start) * bpp > limit) return false;
      out.insert(out.end(), p + start * bpp, p + x * bpp);
      active += x - start;
      if (x < w) {  // the run ends inside the row; one spanning rows stays open
        putCounts(out.data() + open, transparent, active);
        open = kClosed;
        transparent = 0;
      }
    }
  }
  if (open != kClosed) putCounts(out.data() + open, transparent, active);
  return true;
}

// A checked encoding: `body` is mode 0's or 1's packed rows of `bounds`
// (mode 0: the region), or mode 2's runs, whose active pixels lie in `bounds`.
struct Encoded {
  std::uint8_t mode;
  Region bounds;
  std::span<const std::byte> body;
};

[[noreturn]] void badEncoding(const Region& region, Image::Format format, const std::string& why) {
  throw DecodeError("sparse region " + region.ToString() + " (" + FormatName(format) + "): " + why);
}

Encoded parseEncoded(std::span<const std::byte> bytes, const Region& region, Image::Format format) {
  const auto fail = [&](const std::string& why) { badEncoding(region, format, why); };
  const std::size_t bpp = BytesPerPixel(format);
  if (bytes.size() < kSparseHeaderBytes)
    fail(std::to_string(bytes.size()) + " bytes, shorter than the " + std::to_string(kSparseHeaderBytes) +
         "-byte header");
  const auto mode = std::uint8_t(bytes[0]);
  if (bytes[1] != std::byte{0} || bytes[2] != std::byte{0} || bytes[3] != std::byte{0})
    fail("header bytes 1-3 are not zero");
  const std::span<const std::byte> body = bytes.subspan(kSparseHeaderBytes);
  switch (mode) {
    case kDenseMode:
      if (body.size() != region.Pixels() * bpp)
        fail("dense: " + std::to_string(body.size()) + " pixel bytes, expected " +
             std::to_string(region.Pixels() * bpp));
      return Encoded{mode, region, body};
    case kRectMode: {
      if (body.size() < kSparseRectBytes)
        fail("rect: " + std::to_string(body.size()) + " bytes after the header, expected at least " +
             std::to_string(kSparseRectBytes));
      std::uint32_t v[4];
      std::memcpy(v, body.data(), sizeof v);
      const Region rect{v[0], v[1], v[2], v[3]};
      if (!Contains(Region{0, 0, region.w, region.h}, rect)) fail("rect " + rect.ToString() + " is outside the region");
      const std::span<const std::byte> pixels = body.subspan(kSparseRectBytes);
      if (pixels.size() != rect.Pixels() * bpp)
        fail("rect " + rect.ToString() + ": " + std::to_string(pixels.size()) + " pixel bytes, expected " +
             std::to_string(rect.Pixels() * bpp));
      return Encoded{mode, Region{region.x + rect.x, region.y + rect.y, rect.w, rect.h}, pixels};
    }
    case kRleMode: {
      Region bounds{region.x, region.y, 0, 0};
      std::uint64_t covered = 0;
      std::size_t pos = 0;
      for (std::size_t run = 0; pos < body.size(); ++run) {
        const auto which = [run] { return "rle: run " + std::to_string(run) + ": "; };
        if (body.size() - pos < kSparseRunBytes)
          fail(which() + std::to_string(body.size() - pos) + " bytes left, a run's counts take " +
               std::to_string(kSparseRunBytes));
        std::uint32_t counts[2];
        std::memcpy(counts, body.data() + pos, sizeof counts);
        pos += kSparseRunBytes;
        const std::uint64_t first = covered + counts[0], end = first + counts[1];
        if (end > region.Pixels())
          fail(which() + "reaches pixel " + std::to_string(end) + ", the region has " +
               std::to_string(region.Pixels()));
        if (body.size() - pos < std::size_t(counts[1]) * bpp)
          fail(which() + std::to_string(counts[1]) + " active pixels need " +
               std::to_string(std::size_t(counts[1]) * bpp) + " bytes, " + std::to_string(body.size() - pos) + " left");
        pos += std::size_t(counts[1]) * bpp;
        if (counts[1] > 0) {
          const auto r0 = unsigned(first / region.w), r1 = unsigned((end - 1) / region.w);
          const Region rows = r0 == r1 ? Region{region.x + unsigned(first % region.w), region.y + r0, counts[1], 1}
                                       : Region{region.x, region.y + r0, region.w, r1 - r0 + 1};
          bounds = BoundingUnion(bounds, rows);
        }
        covered = end;
      }
      return Encoded{mode, bounds, body};
    }
    default:
      fail("mode " + std::to_string(mode) + " (expected 0 dense, 1 rect or 2 rle)");
  }
  return {};
}

// Calls fn(piece, pixels) for each row piece of each active run of a checked
// mode-2 body: the runs cut at the region's row ends.
template <class Fn>
void forEachRunPiece(std::span<const std::byte> body, const Region& region, std::size_t bpp, Fn&& fn) {
  std::uint64_t at = 0;
  for (std::size_t pos = 0; pos < body.size();) {
    std::uint32_t counts[2];
    std::memcpy(counts, body.data() + pos, sizeof counts);
    pos += kSparseRunBytes;
    at += counts[0];
    const std::byte* p = body.data() + pos;
    pos += std::size_t(counts[1]) * bpp;
    for (std::uint32_t left = counts[1]; left > 0;) {
      const auto col = unsigned(at % region.w);
      const unsigned n = std::min(left, region.w - col);
      fn(Region{region.x + col, region.y + unsigned(at / region.w), n, 1}, p);
      p += std::size_t(n) * bpp;
      at += n;
      left -= n;
    }
  }
}

}  // namespace

std::vector<std::byte> EncodeRegion(const Image& image, const Region& region, Sparse sparse,
                                    std::size_t spareCapacity) {
  CheckInside(image, region, "aura::EncodeRegion()");
  AURA_ASSERT(region.Pixels() <= 0xFFFFFFFFu,
              "aura::EncodeRegion(): region " + region.ToString() + " has more pixels than a run count holds");
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t dense = kSparseHeaderBytes + region.Pixels() * bpp;
  std::vector<std::byte> out;
  out.reserve(dense + spareCapacity);
  const auto header = [&](std::uint8_t mode) {
    out.assign(kSparseHeaderBytes, std::byte{0});
    out[0] = std::byte{mode};
  };
  if (sparse == Sparse::Rect) {
    const Region b = ActiveBounds(image, region);
    if (kSparseHeaderBytes + kSparseRectBytes + b.Pixels() * bpp <= dense) {
      header(kRectMode);
      out.resize(kSparseHeaderBytes + kSparseRectBytes);
      const std::uint32_t rect[4] = {b.x - region.x, b.y - region.y, b.w, b.h};
      std::memcpy(out.data() + kSparseHeaderBytes, rect, sizeof rect);
      AppendRows(out, image, b);
      return out;
    }
  } else if (sparse == Sparse::Rle) {
    header(kRleMode);
    const bool smaller = image.GetFormat() == Image::Format::RGBA8 ? appendRuns<Alpha8>(out, image, region, dense)
                                                                   : appendRuns<AlphaF>(out, image, region, dense);
    if (smaller) return out;
  }
  header(kDenseMode);
  AppendRows(out, image, region);
  return out;
}

Region PasteEncoded(std::span<const std::byte> encoded, const Region& region, Image& image) {
  CheckInside(image, region, "aura::PasteEncoded()");
  const Encoded e = parseEncoded(encoded, region, image.GetFormat());
  const std::size_t bpp = image.BytesPerPixel();
  if (e.mode == kRleMode)
    forEachRunPiece(e.body, region, bpp, [&](const Region& piece, const std::byte* p) {
      std::memcpy(image.Data() + (std::size_t(piece.y) * image.Width() + piece.x) * bpp, p, piece.w * bpp);
    });
  else
    UnpackRegion(e.body, e.bounds, image);
  return e.bounds;
}

Region Compositor::OverEncoded(Image& image, const Region& region, std::span<const std::byte> encoded,
                               Side side) const {
  CheckInside(image, region, "aura::Compositor::OverEncoded()");
  const Encoded e = parseEncoded(encoded, region, image.GetFormat());
  if (e.bounds.Empty()) return e.bounds;
  const PerfScope scope(monitor_, "compose");
  if (e.mode == kRleMode)
    doOverRuns(image, region, e.body, e.bounds, side);
  else
    doOver(image, e.bounds, e.body.data(), side);
  return e.bounds;
}

void Compositor::doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region& bounds,
                            Side side) const {
  const std::size_t bpp = image.BytesPerPixel();
  std::vector<std::byte> block(bounds.Pixels() * bpp);
  forEachRunPiece(runs, region, bpp, [&](const Region& piece, const std::byte* p) {
    std::memcpy(block.data() + ((std::size_t(piece.y - bounds.y) * bounds.w) + (piece.x - bounds.x)) * bpp, p,
                piece.w * bpp);
  });
  doOver(image, bounds, block.data(), side);
}

void CpuCompositor::doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region&,
                               Side side) const {
  const RowKernel kernel = rowKernel(image.GetFormat(), mode_, side);
  const std::size_t bpp = image.BytesPerPixel();
  forEachRunPiece(runs, region, bpp, [&](const Region& piece, const std::byte* p) {
    kernel(image.Data() + (std::size_t(piece.y) * image.Width() + piece.x) * bpp, p, piece.w);
  });
}

}  // namespace aura
