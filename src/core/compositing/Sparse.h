// Sparse images, the thesis' SL-sparse, IceT's active pixels: of a mostly
// transparent image only the pixels with alpha != 0 travel. Leaving the
// others out loses nothing for valid premultiplied pixels (colour <= alpha,
// so alpha 0 is transparent black, which `over` leaves unchanged bit for
// bit) and nothing visible for straight ones (eq. 4.4 weighs colour by
// alpha). docs/compositing/sparse.md has the wire format and the rules.
//
// This file holds the header and the entry points; each sparse form has its
// own file pair (SparseRect, SparseRle). The Sparse setting and its aura.cfg
// names are in StrategyTable.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "aura/Image.h"
#include "core/compositing/Region.h"
#include "core/compositing/StrategyTable.h"

namespace aura {

// The encoded form: a 4-byte header (u8 mode, 3 zero bytes), then
//   mode 0, dense: the region's packed rows;
//   mode 1, rect:  u32 x, y, w, h of ActiveBounds relative to the region's
//                  origin (all 0 if empty), then that rectangle's packed rows;
//   mode 2, rle:   runs to the end of the bytes, each u32 transparent count,
//                  u32 active count, then the active pixels; runs follow the
//                  packed row order across rows; pixels after the last run
//                  are transparent.
// All little-endian, pixels stay 4-byte aligned.
inline constexpr std::size_t kSparseHeaderBytes = 4;
inline constexpr std::size_t kSparseRectBytes = 16;  // the rectangle after the header
inline constexpr std::size_t kSparseRunBytes = 8;    // a run's two counts

inline constexpr std::uint8_t kSparseDenseMode = 0, kSparseRectMode = 1, kSparseRleMode = 2;  // the mode byte

// `region` in mode 1 (Rect) or 2 (Rle), or in mode 0 where that is smaller
// (and for Off): the size is kSparseHeaderBytes + min(P·bpp, the sparse
// body). One pass over the pixels. `spareCapacity` as for PackRegion.
// UsageError if the region is outside the image or has 2^32 pixels or more.
std::vector<std::byte> EncodeRegion(const Image& image, const Region& region, Sparse sparse,
                                    std::size_t spareCapacity = 0);
// Writes the pixels that `encoded` (an encoding of `region` in the image's
// format) carries into the image; the ones it leaves out stay as they are.
// Returns the bounding rectangle of what it carries (mode 0: the region).
// DecodeError "sparse region 8x8+0+0 (RGBA8): ..." for bytes that are not
// such an encoding, checked before any pixel is written; UsageError if the
// region is outside the image.
Region PasteEncoded(std::span<const std::byte> encoded, const Region& region, Image& image);

// For the compositors and the codec files: a checked encoding. `body` is
// mode 0's or 1's packed rows of `bounds` (mode 0: the region), or mode 2's
// runs, whose active pixels lie in `bounds`.
struct EncodedRegion {
  std::uint8_t mode;
  Region bounds;
  std::span<const std::byte> body;
};
// Checks `bytes` as an encoding of `region` in `format`: the DecodeError of
// PasteEncoded if they are not one.
EncodedRegion ParseEncoded(std::span<const std::byte> bytes, const Region& region, Image::Format format);
// Throws that DecodeError: "sparse region 8x8+0+0 (RGBA8): <why>".
[[noreturn]] void BadSparseRegion(const Region& region, Image::Format format, const std::string& why);

}  // namespace aura
