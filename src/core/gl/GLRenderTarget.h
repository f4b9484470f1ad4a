// The framebuffer object a context renders into: a colour texture of the
// configured format plus a depth-stencil renderbuffer (24-bit depth for
// rendering; 32-bit float for the display's stencil compositing, which must
// compare the depths the ranks read back exactly as sent).
#pragma once

#include "aura/sdk/RenderTarget.h"
#include "core/gl/GL.h"

namespace aura {

// Needs its context current for every call, the destructor included.
class GLRenderTarget final : public RenderTarget {
 public:
  enum class Depth : std::uint8_t { Unorm24, Float32 };  // each with 8 stencil bits

  GLRenderTarget(const GL& gl, unsigned width, unsigned height, Format format, Depth depth = Depth::Unorm24);
  ~GLRenderTarget() override;
  GLRenderTarget(const GLRenderTarget&) = delete;
  GLRenderTarget& operator=(const GLRenderTarget&) = delete;

  unsigned Width() const override { return width_; }
  unsigned Height() const override { return height_; }
  Format GetFormat() const override { return format_; }
  Image ReadColor() const override;
  std::vector<float> ReadDepth() const override;

  GLuint Framebuffer() const { return framebuffer_; }
  GLuint ColorTexture() const { return color_; }

 private:
  const GL& gl_;
  unsigned width_, height_;
  Format format_;
  GLuint framebuffer_ = 0;
  GLuint color_ = 0;
  GLuint depthStencil_ = 0;
};

}  // namespace aura
