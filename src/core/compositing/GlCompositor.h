// The Compositor in OpenGL (thesis 4.2.3), <SortLast compose="gl">:
// premultiplied `over` by glDrawPixels with blending, in a framebuffer of its
// own in the context it is given.
#pragma once

#include <memory>

#include "core/compositing/Compositor.h"
#include "core/gl/PixelCanvas.h"

namespace aura {

struct Config;
class RenderContext;

// Per call: draws the image's region into its framebuffer, draws `incoming`
// with blending (Front: glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA), incoming
// over what is there; Behind: glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE),
// what is there over incoming) and reads the region back. The blend runs in
// float, so RGBA8 results are rounded once: within 1/255 of CpuCompositor's
// (each is within 1/2 of the exact value); RGBA32F ones within 1e-6. Only
// premultiplied alpha: straight alpha (thesis eq. 4.4) divides by the new
// alpha, which blending cannot. Makes the context current for each call
// and leaves the context's state as it found it.
class GlCompositor final : public Compositor {
 public:
  // UsageError "aura::GlCompositor: straight alpha (thesis eq. 4.4) is
  // CPU-only: ..." for AlphaMode::Straight.
  explicit GlCompositor(RenderContext& context, AlphaMode mode = AlphaMode::Premultiplied);

 private:
  void doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const override;

  mutable PixelCanvas canvas_;
};

// The compositor that <SortLast compose> and <SortLast premultiplied> ask
// for: a CpuCompositor of that alpha mode, or a GlCompositor in `context`
// (which compose="gl" needs). ConfigError for compose="gl" with
// premultiplied="off", since the GlCompositor is premultiplied only.
std::unique_ptr<Compositor> CreateCompositor(const Config& config, RenderContext* context);

}  // namespace aura
