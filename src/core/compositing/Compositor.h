// Blending pixels that arrive into an image region: the interface the
// strategies and the display use, whose CPU (CpuCompositor.h) and GL
// (GlCompositor.h) implementations share its checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "aura/Image.h"
#include "core/compositing/Region.h"

namespace aura {

class PerformanceMonitor;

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
  // the pixels it leaves out are skipped (Sparse.h); one
  // doOver for a dense or rect encoding, doOverRuns for runs. Returns and
  // throws what PasteEncoded does.
  Region OverEncoded(Image& image, const Region& region, std::span<const std::byte> encoded, Side side) const;
  // image over a uniform background colour (given as stored, like a
  // glClear value), on the whole image: the finished frame's last step.
  // Nothing happens for transparent black.
  void OverBackground(Image& image, const Color& background) const;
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

}  // namespace aura
