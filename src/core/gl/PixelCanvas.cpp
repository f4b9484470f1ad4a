#include "core/gl/PixelCanvas.h"

#include <algorithm>
#include <array>

#include "core/gl/RenderContext.h"
#include "core/gl/GLRenderTarget.h"

namespace aura {
namespace {

constexpr std::array<GLenum, 5> kCapabilities{GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_DITHER};

GLenum pixelType(Image::Format format) { return format == Image::Format::RGBA8 ? GL_UNSIGNED_BYTE : GL_FLOAT; }

}  // namespace

// What a Pass changes, as it found it: the processors that share the context
// (opengl renders in it on a slave) must find their state unchanged.
struct PixelCanvas::Pass::Saved {
  GLint drawFramebuffer = 0, readFramebuffer = 0, program = 0;
  GLint unpackBuffer = 0, packBuffer = 0;
  GLint unpackAlignment = 4, packAlignment = 4, unpackRowLength = 0, packRowLength = 0;
  std::array<GLboolean, kCapabilities.size()> enabled{};
  GLint blend[4] = {}, blendEquation[2] = {};
  GLboolean depthMask = GL_TRUE;
  GLint depthFunc = GL_LESS;
  GLint stencilFunc = GL_ALWAYS, stencilRef = 0, stencilValueMask = 0, stencilWriteMask = 0;
  GLint stencilOp[3] = {};
  GLboolean colorMask[4] = {};

  explicit Saved(const GL& gl) {
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawFramebuffer);
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &readFramebuffer);
    gl.GetIntegerv(GL_CURRENT_PROGRAM, &program);
    gl.GetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpackBuffer);
    gl.GetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &packBuffer);
    gl.GetIntegerv(GL_UNPACK_ALIGNMENT, &unpackAlignment);
    gl.GetIntegerv(GL_PACK_ALIGNMENT, &packAlignment);
    gl.GetIntegerv(GL_UNPACK_ROW_LENGTH, &unpackRowLength);
    gl.GetIntegerv(GL_PACK_ROW_LENGTH, &packRowLength);
    for (std::size_t i = 0; i < kCapabilities.size(); ++i) enabled[i] = gl.IsEnabled(kCapabilities[i]);
    gl.GetIntegerv(GL_BLEND_SRC_RGB, &blend[0]);
    gl.GetIntegerv(GL_BLEND_DST_RGB, &blend[1]);
    gl.GetIntegerv(GL_BLEND_SRC_ALPHA, &blend[2]);
    gl.GetIntegerv(GL_BLEND_DST_ALPHA, &blend[3]);
    gl.GetIntegerv(GL_BLEND_EQUATION_RGB, &blendEquation[0]);
    gl.GetIntegerv(GL_BLEND_EQUATION_ALPHA, &blendEquation[1]);
    gl.GetBooleanv(GL_DEPTH_WRITEMASK, &depthMask);
    gl.GetIntegerv(GL_DEPTH_FUNC, &depthFunc);
    gl.GetIntegerv(GL_STENCIL_FUNC, &stencilFunc);
    gl.GetIntegerv(GL_STENCIL_REF, &stencilRef);
    gl.GetIntegerv(GL_STENCIL_VALUE_MASK, &stencilValueMask);
    gl.GetIntegerv(GL_STENCIL_WRITEMASK, &stencilWriteMask);
    gl.GetIntegerv(GL_STENCIL_FAIL, &stencilOp[0]);
    gl.GetIntegerv(GL_STENCIL_PASS_DEPTH_FAIL, &stencilOp[1]);
    gl.GetIntegerv(GL_STENCIL_PASS_DEPTH_PASS, &stencilOp[2]);
    gl.GetBooleanv(GL_COLOR_WRITEMASK, colorMask);
  }

  void restore(const GL& gl) const {
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(drawFramebuffer));
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(readFramebuffer));
    gl.UseProgram(GLuint(program));
    gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, GLuint(unpackBuffer));
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, GLuint(packBuffer));
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, unpackAlignment);
    gl.PixelStorei(GL_PACK_ALIGNMENT, packAlignment);
    gl.PixelStorei(GL_UNPACK_ROW_LENGTH, unpackRowLength);
    gl.PixelStorei(GL_PACK_ROW_LENGTH, packRowLength);
    for (std::size_t i = 0; i < kCapabilities.size(); ++i)
      enabled[i] ? gl.Enable(kCapabilities[i]) : gl.Disable(kCapabilities[i]);
    gl.BlendFuncSeparate(GLenum(blend[0]), GLenum(blend[1]), GLenum(blend[2]), GLenum(blend[3]));
    gl.BlendEquationSeparate(GLenum(blendEquation[0]), GLenum(blendEquation[1]));
    gl.DepthMask(depthMask);
    gl.DepthFunc(GLenum(depthFunc));
    gl.StencilFunc(GLenum(stencilFunc), stencilRef, GLuint(stencilValueMask));
    gl.StencilMask(GLuint(stencilWriteMask));
    gl.StencilOp(GLenum(stencilOp[0]), GLenum(stencilOp[1]), GLenum(stencilOp[2]));
    gl.ColorMask(colorMask[0], colorMask[1], colorMask[2], colorMask[3]);
  }
};

PixelCanvas::Pass::Pass(const GL& gl, GLuint framebuffer, unsigned width, unsigned height, Image::Format format)
    : gl_(gl), width_(width), height_(height), format_(format), saved_(std::make_unique<Saved>(gl)) {
  gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  gl_.UseProgram(0);  // a bound program would shade the pixels' fragments
  gl_.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  gl_.PixelStorei(GL_PACK_ROW_LENGTH, 0);
  for (const GLenum cap : kCapabilities) gl_.Disable(cap);
  gl_.DepthMask(GL_TRUE);
  gl_.StencilMask(0xff);
  gl_.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl_.WindowPos2i(0, 0);
}

PixelCanvas::Pass::~Pass() { saved_->restore(gl_); }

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
