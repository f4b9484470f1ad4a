// The alpha tests of the two formats and the scans along a row that find
// the active pixels (alpha != 0): shared by ActiveBounds (Region.cpp) and
// the rle encoder (SparseRle.cpp), and by nothing else.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "aura/Image.h"
#include "core/base/Bytes.h"
#include "core/compositing/Region.h"

namespace aura {

// The alpha tests of the two formats, for one pixel and for four at once
// (one branch per four pixels where runs are long). RGBA8 tests a pixel as
// one 32-bit word against a mask of its alpha byte, built from the bytes so
// that it does not depend on the host's byte order. Float alpha is tested
// by its bits without the sign, the same as alpha != 0.0f.
struct Alpha8 {
  static constexpr std::size_t kBytes = 4;
  static constexpr std::uint32_t kMask = std::bit_cast<std::uint32_t>(std::array<std::uint8_t, 4>{0, 0, 0, 0xFF});
  static std::uint32_t alpha(const std::byte* p, std::size_t i) {
    return LoadAt<std::uint32_t>(p + 4 * i) & kMask;
  }
  static bool active(const std::byte* p) { return alpha(p, 0) != 0; }
  static bool anyOf4(const std::byte* p) { return (alpha(p, 0) | alpha(p, 1) | alpha(p, 2) | alpha(p, 3)) != 0; }
  static bool allOf4(const std::byte* p) {
    return (int(alpha(p, 0) != 0) & int(alpha(p, 1) != 0) & int(alpha(p, 2) != 0) & int(alpha(p, 3) != 0)) != 0;
  }
};

struct AlphaF {
  static constexpr std::size_t kBytes = 16;
  static std::uint32_t alpha(const std::byte* p, std::size_t i) {
    return LoadAt<std::uint32_t>(p + 16 * i + 12) & 0x7FFFFFFFu;
  }
  static bool active(const std::byte* p) { return alpha(p, 0) != 0; }
  static bool anyOf4(const std::byte* p) { return (alpha(p, 0) | alpha(p, 1) | alpha(p, 2) | alpha(p, 3)) != 0; }
  static bool allOf4(const std::byte* p) {
    return (int(alpha(p, 0) != 0) & int(alpha(p, 1) != 0) & int(alpha(p, 2) != 0) & int(alpha(p, 3) != 0)) != 0;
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

// Row r of `region`, in an image of `bpp` bytes per pixel.
inline const std::byte* rowOf(const Image& image, const Region& region, unsigned r, std::size_t bpp) {
  return image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp;
}

}  // namespace aura
