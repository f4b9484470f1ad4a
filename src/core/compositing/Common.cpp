#include "core/compositing/Common.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "aura/Error.h"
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

std::string sizeText(unsigned w, unsigned h) { return std::to_string(w) + "x" + std::to_string(h); }

const char* formatName(Image::Format format) { return format == Image::Format::RGBA8 ? "RGBA8" : "RGBA32F"; }

// Bit 7 of a tile's format byte: a depth plane follows the pixels.
constexpr std::uint8_t kTileDepthFlag = 0x80;

void checkInside(const Image& image, const Region& region, const char* function) {
  AURA_ASSERT(Contains(FullRegion(image), region), std::string(function) + ": region " + region.ToString() +
                                                       " is outside the " +
                                                       sizeText(image.Width(), image.Height()) + " image");
}

// Appends `region`'s rows, packed (one block copy for whole rows).
void appendRows(std::vector<std::byte>& bytes, const Image& image, const Region& region) {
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
  std::vector<std::byte> bytes;
  bytes.reserve(RegionBytes(region, image.GetFormat()) + spareCapacity);
  appendRows(bytes, image, region);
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

void Compositor::Over(Image& image, const Region& region, std::span<const std::byte> incoming, Side side) const {
  checkInside(image, region, "aura::Compositor::Over()");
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
  const bool depth = !tile.depth.empty();
  AURA_ASSERT(!depth || tile.depth.size() == tile.region.Pixels(),
              "aura::WriteTile(): " + std::to_string(tile.depth.size()) + " depths for region " +
                  tile.region.ToString());
  w.Put(std::uint8_t(std::uint8_t(tile.pixels.GetFormat()) | (depth ? kTileDepthFlag : 0)));
  w.PutBytes(std::span(tile.pixels.Data(), tile.pixels.ByteSize()));
  if (depth) w.PutArray(tile.depth.data(), tile.depth.size());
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
    r.Fail("pixels: " + sizeText(tile.region.w, tile.region.h) + " " + formatName(f) + (depth ? "+depth" : "") +
           " pixels need more than the " + std::to_string(r.Remaining()) + " bytes left");
  tile.pixels = Image(f, tile.region.w, tile.region.h);
  const auto bytes = r.GetBytes(tile.pixels.ByteSize(), "pixels");
  if (!bytes.empty()) std::memcpy(tile.pixels.Data(), bytes.data(), bytes.size());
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

// --- sparse images -----------------------------------------------------------

namespace {

// The alpha tests of the two formats, for one pixel and for four at once
// (one branch per four pixels where runs are long). RGBA8 tests a pixel as
// one 32-bit word against a mask of its alpha byte, built from the bytes so
// that it does not depend on the host's byte order. Float alpha is tested
// by its bits without the sign, the same as alpha != 0.0f.
struct Alpha8 {
  static constexpr std::size_t kBytes = 4;
  static constexpr std::uint32_t kMask = std::bit_cast<std::uint32_t>(std::array<std::uint8_t, 4>{0, 0, 0, 0xFF});
  static std::uint32_t alpha(const std::byte* p, std::size_t i) {
    std::uint32_t v;
    std::memcpy(&v, p + 4 * i, sizeof v);
    return v & kMask;
  }
  static bool active(const std::byte* p) { return alpha(p, 0) != 0; }
  static bool anyOf4(const std::byte* p) { return (alpha(p, 0) | alpha(p, 1) | alpha(p, 2) | alpha(p, 3)) != 0; }
  static bool allOf4(const std::byte* p) {
    return (alpha(p, 0) != 0) & (alpha(p, 1) != 0) & (alpha(p, 2) != 0) & (alpha(p, 3) != 0);
  }
};

struct AlphaF {
  static constexpr std::size_t kBytes = 16;
  static std::uint32_t alpha(const std::byte* p, std::size_t i) {
    std::uint32_t v;
    std::memcpy(&v, p + 16 * i + 12, sizeof v);
    return v & 0x7FFFFFFFu;
  }
  static bool active(const std::byte* p) { return alpha(p, 0) != 0; }
  static bool anyOf4(const std::byte* p) { return (alpha(p, 0) | alpha(p, 1) | alpha(p, 2) | alpha(p, 3)) != 0; }
  static bool allOf4(const std::byte* p) {
    return (alpha(p, 0) != 0) & (alpha(p, 1) != 0) & (alpha(p, 2) != 0) & (alpha(p, 3) != 0);
  }
};

// The first x in [from, to) whose pixel is active (Active) or transparent
// (!Active), or `to`.
template <class Px, bool Active>
unsigned skipWhile(const std::byte* row, unsigned from, unsigned to) {
  const auto at = [row](unsigned x) { return row + std::size_t(x) * Px::kBytes; };
  if constexpr (Active)
    while (from + 4 <= to && Px::allOf4(at(from))) from += 4;
  else
    while (from + 4 <= to && !Px::anyOf4(at(from))) from += 4;
  while (from < to && Px::active(at(from)) == Active) ++from;
  return from;
}

// The last active x in (after, to), or `after`.
template <class Px>
unsigned lastActive(const std::byte* row, unsigned after, unsigned to) {
  const auto at = [row](unsigned x) { return row + std::size_t(x) * Px::kBytes; };
  while (to >= after + 5 && !Px::anyOf4(at(to - 4))) to -= 4;
  for (; to > after + 1; --to)
    if (Px::active(at(to - 1))) return to - 1;
  return after;
}

constexpr std::uint8_t kDenseMode = 0, kRectMode = 1, kRleMode = 2;

const std::byte* rowOf(const Image& image, const Region& region, unsigned r, std::size_t bpp) {
  return image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp;
}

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
  throw DecodeError("sparse region " + region.ToString() + " (" + formatName(format) + "): " + why);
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
  checkInside(image, region, "aura::ActiveBounds()");
  return image.GetFormat() == Image::Format::RGBA8 ? activeBounds<Alpha8>(image, region)
                                                   : activeBounds<AlphaF>(image, region);
}

std::vector<std::byte> EncodeRegion(const Image& image, const Region& region, Sparse sparse,
                                    std::size_t spareCapacity) {
  checkInside(image, region, "aura::EncodeRegion()");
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
      appendRows(out, image, b);
      return out;
    }
  } else if (sparse == Sparse::Rle) {
    header(kRleMode);
    const bool smaller = image.GetFormat() == Image::Format::RGBA8 ? appendRuns<Alpha8>(out, image, region, dense)
                                                                   : appendRuns<AlphaF>(out, image, region, dense);
    if (smaller) return out;
  }
  header(kDenseMode);
  appendRows(out, image, region);
  return out;
}

Region PasteEncoded(std::span<const std::byte> encoded, const Region& region, Image& image) {
  checkInside(image, region, "aura::PasteEncoded()");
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
  checkInside(image, region, "aura::Compositor::OverEncoded()");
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
