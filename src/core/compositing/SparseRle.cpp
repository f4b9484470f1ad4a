#include "core/compositing/SparseRle.h"

#include <string>

#include "core/compositing/ActivePixels.h"

namespace aura {
namespace {

void putCounts(std::byte* at, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t counts[2] = {a, b};
  std::memcpy(at, counts, sizeof counts);
}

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

}  // namespace

bool AppendRuns(std::vector<std::byte>& out, const Image& image, const Region& region, std::size_t limit) {
  return image.GetFormat() == Image::Format::RGBA8 ? appendRuns<Alpha8>(out, image, region, limit)
                                                   : appendRuns<AlphaF>(out, image, region, limit);
}

EncodedRegion ParseRuns(std::span<const std::byte> body, const Region& region, Image::Format format) {
  const auto fail = [&](const std::string& why) { BadSparseRegion(region, format, why); };
  const std::size_t bpp = BytesPerPixel(format);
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
  return EncodedRegion{kSparseRleMode, bounds, body};
}

}  // namespace aura
