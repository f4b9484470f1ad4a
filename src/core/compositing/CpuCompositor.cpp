#include "core/compositing/CpuCompositor.h"

#include <cstdint>

#include "core/compositing/OverKernels.h"
#include "core/compositing/SparseRle.h"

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

void CpuCompositor::doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region&,
                               Side side) const {
  const RowKernel kernel = rowKernel(image.GetFormat(), mode_, side);
  const std::size_t bpp = image.BytesPerPixel();
  ForEachRunPiece(runs, region, bpp, [&](const Region& piece, const std::byte* p) {
    kernel(image.Data() + (std::size_t(piece.y) * image.Width() + piece.x) * bpp, p, piece.w);
  });
}

}  // namespace aura
