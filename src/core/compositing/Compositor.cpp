#include "core/compositing/Compositor.h"

#include <cstring>
#include <string>
#include <vector>

#include "aura/Error.h"
#include "core/compositing/Sparse.h"
#include "core/compositing/SparseRle.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {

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

Region Compositor::OverEncoded(Image& image, const Region& region, std::span<const std::byte> encoded,
                               Side side) const {
  CheckInside(image, region, "aura::Compositor::OverEncoded()");
  const EncodedRegion e = ParseEncoded(encoded, region, image.GetFormat());
  if (e.bounds.Empty()) return e.bounds;
  const PerfScope scope(monitor_, "compose");
  if (e.mode == kSparseRleMode)
    doOverRuns(image, region, e.body, e.bounds, side);
  else
    doOver(image, e.bounds, e.body.data(), side);
  return e.bounds;
}

void Compositor::OverBackground(Image& image, const Color& background) const {
  if (background == Color(0.0f) || image.Width() == 0 || image.Height() == 0) return;
  Image one(image.GetFormat(), 1, 1);
  one.Set(0, 0, background);
  const std::size_t bpp = one.ByteSize();
  std::vector<std::byte> pixels(std::size_t(image.Width()) * image.Height() * bpp);
  for (std::size_t at = 0; at < pixels.size(); at += bpp) std::memcpy(pixels.data() + at, one.Data(), bpp);
  Over(image, Region{0, 0, image.Width(), image.Height()}, pixels, Side::Behind);
}

void Compositor::doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region& bounds,
                            Side side) const {
  const std::size_t bpp = image.BytesPerPixel();
  std::vector<std::byte> block(bounds.Pixels() * bpp);
  ForEachRunPiece(runs, region, bpp, [&](const Region& piece, const std::byte* p) {
    std::memcpy(block.data() + ((std::size_t(piece.y - bounds.y) * bounds.w) + (piece.x - bounds.x)) * bpp, p,
                piece.w * bpp);
  });
  doOver(image, bounds, block.data(), side);
}

}  // namespace aura
