// The offscreen framebuffer a viewport renders into (an FBO).
#pragma once

#include <string>
#include <vector>

#include "aura/Image.h"

namespace aura {

class RenderTarget {
 public:
  enum class Format : std::uint8_t { RGBA8, RGBA16F, RGBA32F };
  virtual ~RenderTarget() = default;

  virtual unsigned Width() const = 0;
  virtual unsigned Height() const = 0;
  virtual Format GetFormat() const = 0;
  // glReadPixels of the colour buffer: RGBA8 for rgba8 (which renders in
  // float and rounds here, once), RGBA32F otherwise.
  virtual Image ReadColor() const = 0;
  // Window depth in [0, 1], bottom row first.
  virtual std::vector<float> ReadDepth() const = 0;
};

RenderTarget::Format ParseRenderTargetFormat(const std::string& name);  // "rgba8" | "rgba16f" | "rgba32f"

}  // namespace aura
