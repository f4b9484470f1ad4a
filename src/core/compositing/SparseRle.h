// Mode 2 of the sparse encoding (Sparse.h): runs in packed row order, each
// a transparent count, an active count and the active pixels.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "aura/Image.h"
#include "core/compositing/Region.h"
#include "core/compositing/Sparse.h"

namespace aura {

// Appends `region`'s runs to `out` (which holds the header) in one pass;
// false as soon as `out` would grow past `limit` bytes (the dense form is
// smaller then).
bool AppendRuns(std::vector<std::byte>& out, const Image& image, const Region& region, std::size_t limit);
// Checks an rle body (the bytes after the header): the bounding rectangle
// of its active pixels and the body; BadSparseRegion otherwise.
EncodedRegion ParseRuns(std::span<const std::byte> body, const Region& region, Image::Format format);

// Calls fn(piece, pixels) for each row piece of each active run of a checked
// rle body (ParseRuns): the runs cut at the region's row ends.
template <class Fn>
void ForEachRunPiece(std::span<const std::byte> body, const Region& region, std::size_t bpp, Fn&& fn) {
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

}  // namespace aura
