#include "core/gl/GLRenderTarget.h"

#include <cstdio>

#include "aura/Error.h"

namespace aura {
namespace {

// rgba8 accumulates in float and is rounded once, when read back: blending
// hundreds of slices into 8 bits rounds every slice (up to 19/255 off the
// exact image for the CT head) and makes bricks drift from the whole render.
GLenum internalFormat(RenderTarget::Format f) {
  switch (f) {
    case RenderTarget::Format::RGBA8:
      return GL_RGBA32F;
    case RenderTarget::Format::RGBA16F:
      return GL_RGBA16F;
    case RenderTarget::Format::RGBA32F:
      return GL_RGBA32F;
  }
  return GL_RGBA32F;
}

// Binds framebuffer for reading with pack alignment 1 and puts both back afterwards.
class ReadScope {
 public:
  ReadScope(const GL& gl, GLuint framebuffer) : gl_(gl) {
    gl_.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous_);
    gl_.GetIntegerv(GL_PACK_ALIGNMENT, &alignment_);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  }
  ~ReadScope() {
    gl_.PixelStorei(GL_PACK_ALIGNMENT, alignment_);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(previous_));
  }
  ReadScope(const ReadScope&) = delete;
  ReadScope& operator=(const ReadScope&) = delete;

 private:
  const GL& gl_;
  GLint previous_ = 0;
  GLint alignment_ = 4;
};

}  // namespace

GLRenderTarget::GLRenderTarget(const GL& gl, unsigned width, unsigned height, Format format, Depth depth)
    : gl_(gl), width_(width), height_(height), format_(format) {
  GLint maxSize = 0;
  gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
  if (width == 0 || height == 0 || width > unsigned(maxSize) || height > unsigned(maxSize))
    throw RenderError("render target: " + std::to_string(width) + "x" + std::to_string(height) +
                      " is outside 1.." + std::to_string(maxSize) + " (GL_MAX_RENDERBUFFER_SIZE)");

  GLint previousTexture = 0, previousRenderbuffer = 0;
  gl_.GetIntegerv(GL_TEXTURE_BINDING_2D, &previousTexture);
  gl_.GetIntegerv(GL_RENDERBUFFER_BINDING, &previousRenderbuffer);

  gl_.GenTextures(1, &color_);
  gl_.BindTexture(GL_TEXTURE_2D, color_);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GLint(internalFormat(format)), GLsizei(width), GLsizei(height), 0, GL_RGBA,
                 GL_FLOAT, nullptr);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);

  gl_.GenRenderbuffers(1, &depthStencil_);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, depthStencil_);
  gl_.RenderbufferStorage(GL_RENDERBUFFER, depth == Depth::Float32 ? GL_DEPTH32F_STENCIL8 : GL_DEPTH24_STENCIL8,
                          GLsizei(width), GLsizei(height));

  gl_.BindTexture(GL_TEXTURE_2D, GLuint(previousTexture));
  gl_.BindRenderbuffer(GL_RENDERBUFFER, GLuint(previousRenderbuffer));

  // Left bound: processors render into the bound framebuffer by default.
  gl_.GenFramebuffers(1, &framebuffer_);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depthStencil_);
  const GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", unsigned(status));
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl_.DeleteFramebuffers(1, &framebuffer_);
    gl_.DeleteRenderbuffers(1, &depthStencil_);
    gl_.DeleteTextures(1, &color_);
    throw RenderError(std::string("render target: framebuffer with colour format ") +
                      (format == Format::RGBA8     ? "rgba8"
                       : format == Format::RGBA16F ? "rgba16f"
                                                   : "rgba32f") +
                      " is incomplete (status " + code + ")");
  }
  CheckGLError(gl_, "render target: creating the framebuffer");
}

GLRenderTarget::~GLRenderTarget() {
  gl_.DeleteFramebuffers(1, &framebuffer_);
  gl_.DeleteRenderbuffers(1, &depthStencil_);
  gl_.DeleteTextures(1, &color_);
}

Image GLRenderTarget::ReadColor() const {
  const bool bytes = format_ == Format::RGBA8;
  Image image(bytes ? Image::Format::RGBA8 : Image::Format::RGBA32F, width_, height_);
  ReadScope scope(gl_, framebuffer_);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl_.ReadPixels(0, 0, GLsizei(width_), GLsizei(height_), GL_RGBA, bytes ? GL_UNSIGNED_BYTE : GL_FLOAT,
                 image.Data());
  return image;
}

std::vector<float> GLRenderTarget::ReadDepth() const {
  std::vector<float> depth(std::size_t(width_) * height_);
  ReadScope scope(gl_, framebuffer_);
  gl_.ReadPixels(0, 0, GLsizei(width_), GLsizei(height_), GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  return depth;
}

}  // namespace aura
