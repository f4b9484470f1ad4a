#pragma once

#include <cstdint>
#include <memory>

#include "aura/Config.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/gl/RenderContext.h"
#include "displayserver/FrameAssembly.h"

namespace aura {

// The display's own GL context and what composites in it, made only where
// the config asks for GL: a SortLast mode that needs depth (stencil: the
// depth resolve, thesis 4.2.4) or compose="gl" (the layers' blending). The
// display is headless: a glfw <Renderer context> becomes osmesa.
struct GlCompositing {
  std::unique_ptr<RenderContext> context;  // first: destroyed after what uses it
  std::unique_ptr<Compositor> blend;       // null: FrameAssembly's CpuCompositor
  std::unique_ptr<DepthCompositor> depth;  // null: the CpuDepthCompositor

  explicit GlCompositing(const Config& config);
};

// How the display assembles frames under `config`, compositing with `gl`;
// expect > 0: the world size every rank must announce.
FrameAssembly::Options AssemblyOptions(const Config& config, std::uint32_t expect, const GlCompositing& gl);

}  // namespace aura
