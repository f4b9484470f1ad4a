// Pixel compositing in OpenGL (thesis 4.1.3): an offscreen framebuffer of
// its own in a given context, written with glDrawPixels at the window origin
// and read back with glReadPixels. The GlCompositor blends in it (thesis
// 4.2.3) and the display's StencilCompositor resolves depth in it (4.2.4).
#pragma once

#include <cstddef>
#include <memory>

#include "aura/Image.h"
#include "core/gl/GL.h"
#include "core/gl/GLStateGuard.h"

namespace aura {

class GLRenderTarget;
class RenderContext;

// The framebuffer grows to the largest size asked for and keeps the image
// format of the last use; its colour is float (RGBA8 images are stored as
// c/255 and rounded to nearest when read back, exactly as they went in) and
// its depth is 32-bit float with 8 stencil bits. Needs a compatibility
// profile context (every RenderContext is one).
class PixelCanvas {
 public:
  explicit PixelCanvas(RenderContext& context);
  ~PixelCanvas();  // makes the context current to free the framebuffer
  PixelCanvas(const PixelCanvas&) = delete;
  PixelCanvas& operator=(const PixelCanvas&) = delete;

  // One use of the canvas, for width x height pixels of `format`: makes the
  // context current, saves the GL state (GLStateGuard), binds the
  // framebuffer and sets a neutral state (no program; no blending, depth,
  // stencil or scissor test, no dithering; every write mask on; tightly
  // packed rows, no pixel buffer bound). The saved state comes back when the
  // Pass goes. Callers set blending, depth and stencil through gl().
  class Pass {
   public:
    Pass(const Pass&) = delete;
    Pass& operator=(const Pass&) = delete;

    const GL& gl() const { return gl_; }
    void DrawColor(const std::byte* pixels) const;  // width x height packed rows of the format
    void DrawDepth(const float* depth) const;       // width x height window depths
    void ReadColor(std::byte* out) const;           // width x height packed rows of the format

   private:
    friend class PixelCanvas;
    Pass(const GL& gl, GLuint framebuffer, unsigned width, unsigned height, Image::Format format);

    const GL& gl_;
    unsigned width_, height_;
    Image::Format format_;
    GLStateGuard guard_;
  };

  // RenderError if the context cannot make a framebuffer that large.
  Pass Begin(unsigned width, unsigned height, Image::Format format);

 private:
  RenderContext& context_;
  std::unique_ptr<GLRenderTarget> target_;
};

}  // namespace aura
