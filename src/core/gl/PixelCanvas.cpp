#include "core/gl/PixelCanvas.h"

#include <algorithm>

#include "core/gl/RenderContext.h"
#include "core/gl/GLRenderTarget.h"

namespace aura {
namespace {

GLenum pixelType(Image::Format format) { return format == Image::Format::RGBA8 ? GL_UNSIGNED_BYTE : GL_FLOAT; }

}  // namespace

PixelCanvas::Pass::Pass(const GL& gl, GLuint framebuffer, unsigned width, unsigned height, Image::Format format)
    : gl_(gl), width_(width), height_(height), format_(format), guard_(gl) {
  gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  gl_.UseProgram(0);  // a bound program would shade the pixels' fragments
  gl_.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  gl_.PixelStorei(GL_PACK_ROW_LENGTH, 0);
  for (const GLenum cap : {GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_DITHER}) gl_.Disable(cap);
  gl_.DepthMask(GL_TRUE);
  gl_.StencilMask(0xff);
  gl_.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl_.WindowPos2i(0, 0);
}

void PixelCanvas::Pass::DrawColor(const std::byte* pixels) const {
  gl_.DrawPixels(GLsizei(width_), GLsizei(height_), GL_RGBA, pixelType(format_), pixels);
}

void PixelCanvas::Pass::DrawDepth(const float* depth) const {
  gl_.DrawPixels(GLsizei(width_), GLsizei(height_), GL_DEPTH_COMPONENT, GL_FLOAT, depth);
}

void PixelCanvas::Pass::ReadColor(std::byte* out) const {
  gl_.ReadPixels(0, 0, GLsizei(width_), GLsizei(height_), GL_RGBA, pixelType(format_), out);
}

PixelCanvas::PixelCanvas(RenderContext& context) : context_(context) {}

PixelCanvas::~PixelCanvas() {
  if (!target_) return;
  try {
    context_.MakeCurrent();
  } catch (...) {
    return;  // no current context: the GL objects go with it
  }
  target_.reset();
}

PixelCanvas::Pass PixelCanvas::Begin(unsigned width, unsigned height, Image::Format format) {
  context_.MakeCurrent();
  const GL& gl = context_.gl();
  const auto targetFormat =
      format == Image::Format::RGBA8 ? RenderTarget::Format::RGBA8 : RenderTarget::Format::RGBA32F;
  if (!target_ || target_->GetFormat() != targetFormat || target_->Width() < width || target_->Height() < height) {
    const unsigned w = std::max(width, target_ ? target_->Width() : 1u);
    const unsigned h = std::max(height, target_ ? target_->Height() : 1u);
    GLint draw = 0, read = 0;
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
    target_.reset();
    target_ = std::make_unique<GLRenderTarget>(gl, w, h, targetFormat, GLRenderTarget::Depth::Float32);
    // The target leaves its own framebuffer bound.
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(draw));
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read));
  }
  return Pass(gl, target_->Framebuffer(), width, height, format);
}

}  // namespace aura
