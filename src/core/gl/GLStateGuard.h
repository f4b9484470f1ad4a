// Saves the GL state that Aura's drawing changes and puts it back when it
// goes out of scope, so the processors that share a context (opengl, the GL
// compositor, the display's stencil compositor) find it as they left it.
#pragma once

#include <array>

#include "core/gl/GL.h"

namespace aura {

// Saves: the draw and read framebuffers, viewport, program, vertex array,
// the array and pixel pack/unpack buffers; the active texture unit and the
// 1D, 2D and 3D textures of units 0 to textureUnits - 1; GL_BLEND,
// GL_DEPTH_TEST, GL_DEPTH_CLAMP, GL_CULL_FACE, GL_SCISSOR_TEST,
// GL_STENCIL_TEST and GL_DITHER; the blend functions and equations; depth
// mask and function; the stencil function, operations and masks (of front
// faces, restored for both); the colour mask; the clear colour, depth and
// stencil; pack and unpack alignment and row length. The context must be
// current when the guard is made and when it goes.
class GLStateGuard {
 public:
  static constexpr unsigned kMaxTextureUnits = 8;

  // UsageError if textureUnits > kMaxTextureUnits.
  explicit GLStateGuard(const GL& gl, unsigned textureUnits = 0);
  ~GLStateGuard();
  GLStateGuard(const GLStateGuard&) = delete;
  GLStateGuard& operator=(const GLStateGuard&) = delete;

 private:
  static constexpr std::array<GLenum, 7> kCapabilities{GL_BLEND,        GL_DEPTH_TEST,   GL_DEPTH_CLAMP, GL_CULL_FACE,
                                                       GL_SCISSOR_TEST, GL_STENCIL_TEST, GL_DITHER};
  static constexpr std::array<GLenum, 4> kPixelStore{GL_PACK_ALIGNMENT, GL_UNPACK_ALIGNMENT, GL_PACK_ROW_LENGTH,
                                                     GL_UNPACK_ROW_LENGTH};

  const GL& gl_;
  unsigned textureUnits_;
  GLint drawFramebuffer_ = 0, readFramebuffer_ = 0, viewport_[4] = {};
  GLint program_ = 0, vertexArray_ = 0, arrayBuffer_ = 0, packBuffer_ = 0, unpackBuffer_ = 0;
  GLint activeTexture_ = GL_TEXTURE0;
  std::array<std::array<GLint, 3>, kMaxTextureUnits> textures_{};  // 1D, 2D, 3D of each unit
  std::array<GLboolean, kCapabilities.size()> enabled_{};
  GLint blendSrcRgb_ = 0, blendDstRgb_ = 0, blendSrcAlpha_ = 0, blendDstAlpha_ = 0;
  GLint blendEquationRgb_ = 0, blendEquationAlpha_ = 0;
  GLboolean depthMask_ = GL_TRUE;
  GLint depthFunc_ = GL_LESS;
  GLint cullFaceMode_ = GL_BACK;
  GLint stencilFunc_ = GL_ALWAYS, stencilRef_ = 0, stencilValueMask_ = 0, stencilWriteMask_ = 0;
  GLint stencilFail_ = 0, stencilDepthFail_ = 0, stencilDepthPass_ = 0;
  GLboolean colorMask_[4] = {};
  GLfloat clearColor_[4] = {}, clearDepth_ = 1.0f;
  GLint clearStencil_ = 0;
  std::array<GLint, kPixelStore.size()> pixelStore_{};
};

}  // namespace aura
