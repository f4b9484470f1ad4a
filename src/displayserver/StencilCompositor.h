// 3D compositing by depth at the display (thesis 4.2.4), for stencil mode:
// every rank sends its whole colour and depth buffers, and the final image
// keeps, per pixel, the colour of the nearest surface. docs/compositing/stencil.md.
#pragma once

#include <span>

#include "aura/Image.h"
#include "core/compositing/Tile.h"
#include "core/gl/PixelCanvas.h"

namespace aura {

class RenderContext;

// The rule both implementations follow exactly, bit for bit: per pixel the
// smallest depth wins; among equal depths the lowest rank wins. So where no
// rank drew (all at the clear depth 1.0), rank 0's colour, its clear colour,
// stays. Depths compare as the floats they are (the GL one uses a 32-bit
// float depth buffer, so nothing is quantised).
class DepthCompositor {
 public:
  virtual ~DepthCompositor() = default;
  // byRank[r] is rank r's tile: the whole width x height frame in `format`,
  // one depth per pixel. UsageError for no tiles or a tile that is not so.
  Image Resolve(unsigned width, unsigned height, Image::Format format, std::span<const Tile> byRank) const;

 private:
  virtual Image doResolve(std::span<const Tile> byRank) const = 0;
};

// The reference, per pixel on the CPU; the tests hold the GL one to it.
class CpuDepthCompositor final : public DepthCompositor {
  Image doResolve(std::span<const Tile> byRank) const override;
};

// The thesis' algorithm in OpenGL, in a framebuffer of its own in `context`:
// rank 0's depth and colour are copied in; for each further rank, a depth
// pass (glDrawPixels GL_DEPTH_COMPONENT, depth test GL_LESS, colour writes
// off) writes 1 to the stencil where its pixel is nearer, then a colour pass
// (glDrawPixels GL_RGBA) writes its colour where the stencil is 1.
class StencilCompositor final : public DepthCompositor {
 public:
  explicit StencilCompositor(RenderContext& context);

 private:
  Image doResolve(std::span<const Tile> byRank) const override;

  mutable PixelCanvas canvas_;
};

}  // namespace aura
