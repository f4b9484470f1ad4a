// Pixel code shared by the compositing strategies: image regions and their
// packing to bytes, tiles of the final image, the CPU Compositor (on the
// `over` kernels of OverKernels.h) and the sparse encodings.
// docs/compositing/common.md has the rounding rules and their error bounds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aura/Image.h"
#include "core/base/Bytes.h"
#include "core/compositing/OverKernels.h"
#include "core/compositing/Region.h"
#include "core/compositing/Tile.h"
#include "core/compositing/StrategyTable.h"

namespace aura {

class PerformanceMonitor;

// --- the Compositor ------------------------------------------------------
enum class AlphaMode : std::uint8_t { Premultiplied, Straight };
// Where incoming pixels lie relative to the pixels already in the image.
enum class Side : std::uint8_t { Front, Behind };

// Blends packed pixels into a region of an image: one call per region, so a
// GL implementation (glDrawPixels with blending) can replace the CPU one.
class Compositor {
 public:
  virtual ~Compositor() = default;
  // image[region] = incoming over image[region] (Front) or image[region] over
  // incoming (Behind). `incoming` holds the region's packed rows in the
  // image's format. UsageError if the region is outside the image or
  // `incoming` has the wrong size.
  void Over(Image& image, const Region& region, std::span<const std::byte> incoming, Side side) const;
  // The same for `encoded` from EncodeRegion, blended on the encoded form:
  // the pixels it leaves out are skipped (see "sparse images" below); one
  // doOver for a dense or rect encoding, doOverRuns for runs. Returns and
  // throws what PasteEncoded does.
  Region OverEncoded(Image& image, const Region& region, std::span<const std::byte> encoded, Side side) const;
  // Times every Over and OverEncoded as the scope "compose"; null: off.
  void SetMonitor(PerformanceMonitor* monitor) { monitor_ = monitor; }

 private:
  virtual void doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const = 0;
  // Blends the runs of a checked rle encoding of `region` (the bytes after
  // the header), whose active pixels lie in `bounds` (not empty). This
  // default puts them into a bounds-sized block, transparent elsewhere, for
  // one doOver: right where a call has a fixed cost (GL).
  virtual void doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region& bounds,
                          Side side) const;

  PerformanceMonitor* monitor_ = nullptr;
};

// The vectorised CPU kernels above, row by row (one call for full-width
// regions).
class CpuCompositor final : public Compositor {
 public:
  explicit CpuCompositor(AlphaMode mode = AlphaMode::Premultiplied) : mode_(mode) {}
  AlphaMode Mode() const { return mode_; }

 private:
  void doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const override;
  // Run by run, the transparent ones skipped.
  void doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region& bounds,
                  Side side) const override;
  AlphaMode mode_;
};

// --- sparse images ---------------------------------------------------------
// The thesis' SL-sparse, IceT's active pixels: of a mostly transparent
// image only the pixels with alpha != 0 travel. Leaving the others out
// loses nothing for valid premultiplied pixels (colour <= alpha, so alpha 0
// is transparent black, which `over` leaves unchanged bit for bit) and
// nothing visible for straight ones (eq. 4.4 weighs colour by alpha).
// docs/compositing/sparse.md has the wire format and the rules.
// The Sparse setting and its names are in StrategyTable.h.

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

}  // namespace aura
