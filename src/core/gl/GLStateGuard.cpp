#include "core/gl/GLStateGuard.h"

#include <cstddef>
#include <string>

#include "aura/Error.h"

namespace aura {
namespace {

constexpr std::array<std::array<GLenum, 2>, 3> kTextureTargets{
    {{GL_TEXTURE_1D, GL_TEXTURE_BINDING_1D}, {GL_TEXTURE_2D, GL_TEXTURE_BINDING_2D},
     {GL_TEXTURE_3D, GL_TEXTURE_BINDING_3D}}};

}  // namespace

GLStateGuard::GLStateGuard(const GL& gl, unsigned textureUnits) : gl_(gl), textureUnits_(textureUnits) {
  AURA_ASSERT(textureUnits <= kMaxTextureUnits, "aura::GLStateGuard::GLStateGuard(): " +
                                                    std::to_string(textureUnits) + " texture units, at most " +
                                                    std::to_string(kMaxTextureUnits));
  // The single integers, by the query that reads each.
  const struct {
    GLenum query;
    GLint GLStateGuard::*value;
  } integers[] = {
      {GL_DRAW_FRAMEBUFFER_BINDING, &GLStateGuard::drawFramebuffer_},
      {GL_READ_FRAMEBUFFER_BINDING, &GLStateGuard::readFramebuffer_},
      {GL_CURRENT_PROGRAM, &GLStateGuard::program_},
      {GL_VERTEX_ARRAY_BINDING, &GLStateGuard::vertexArray_},
      {GL_ARRAY_BUFFER_BINDING, &GLStateGuard::arrayBuffer_},
      {GL_PIXEL_PACK_BUFFER_BINDING, &GLStateGuard::packBuffer_},
      {GL_PIXEL_UNPACK_BUFFER_BINDING, &GLStateGuard::unpackBuffer_},
      {GL_ACTIVE_TEXTURE, &GLStateGuard::activeTexture_},
      {GL_BLEND_SRC_RGB, &GLStateGuard::blendSrcRgb_},
      {GL_BLEND_DST_RGB, &GLStateGuard::blendDstRgb_},
      {GL_BLEND_SRC_ALPHA, &GLStateGuard::blendSrcAlpha_},
      {GL_BLEND_DST_ALPHA, &GLStateGuard::blendDstAlpha_},
      {GL_BLEND_EQUATION_RGB, &GLStateGuard::blendEquationRgb_},
      {GL_BLEND_EQUATION_ALPHA, &GLStateGuard::blendEquationAlpha_},
      {GL_DEPTH_FUNC, &GLStateGuard::depthFunc_},
      {GL_CULL_FACE_MODE, &GLStateGuard::cullFaceMode_},
      {GL_STENCIL_FUNC, &GLStateGuard::stencilFunc_},
      {GL_STENCIL_REF, &GLStateGuard::stencilRef_},
      {GL_STENCIL_VALUE_MASK, &GLStateGuard::stencilValueMask_},
      {GL_STENCIL_WRITEMASK, &GLStateGuard::stencilWriteMask_},
      {GL_STENCIL_FAIL, &GLStateGuard::stencilFail_},
      {GL_STENCIL_PASS_DEPTH_FAIL, &GLStateGuard::stencilDepthFail_},
      {GL_STENCIL_PASS_DEPTH_PASS, &GLStateGuard::stencilDepthPass_},
      {GL_STENCIL_CLEAR_VALUE, &GLStateGuard::clearStencil_},
  };
  for (const auto& i : integers) gl_.GetIntegerv(i.query, &(this->*i.value));
  gl_.GetIntegerv(GL_VIEWPORT, viewport_);
  for (unsigned unit = 0; unit < textureUnits_; ++unit) {
    gl_.ActiveTexture(GL_TEXTURE0 + unit);
    for (std::size_t t = 0; t < kTextureTargets.size(); ++t)
      gl_.GetIntegerv(kTextureTargets[t][1], &textures_[unit][t]);
  }
  gl_.ActiveTexture(GLenum(activeTexture_));
  for (std::size_t i = 0; i < kCapabilities.size(); ++i) enabled_[i] = gl_.IsEnabled(kCapabilities[i]);
  gl_.GetBooleanv(GL_DEPTH_WRITEMASK, &depthMask_);
  gl_.GetBooleanv(GL_COLOR_WRITEMASK, colorMask_);
  gl_.GetFloatv(GL_COLOR_CLEAR_VALUE, clearColor_);
  gl_.GetFloatv(GL_DEPTH_CLEAR_VALUE, &clearDepth_);
  for (std::size_t i = 0; i < kPixelStore.size(); ++i) gl_.GetIntegerv(kPixelStore[i], &pixelStore_[i]);
}

GLStateGuard::~GLStateGuard() {
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(drawFramebuffer_));
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(readFramebuffer_));
  gl_.Viewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
  gl_.UseProgram(GLuint(program_));
  gl_.BindVertexArray(GLuint(vertexArray_));
  gl_.BindBuffer(GL_ARRAY_BUFFER, GLuint(arrayBuffer_));
  gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, GLuint(packBuffer_));
  gl_.BindBuffer(GL_PIXEL_UNPACK_BUFFER, GLuint(unpackBuffer_));
  for (unsigned unit = 0; unit < textureUnits_; ++unit) {
    gl_.ActiveTexture(GL_TEXTURE0 + unit);
    for (std::size_t t = 0; t < kTextureTargets.size(); ++t)
      gl_.BindTexture(kTextureTargets[t][0], GLuint(textures_[unit][t]));
  }
  gl_.ActiveTexture(GLenum(activeTexture_));
  for (std::size_t i = 0; i < kCapabilities.size(); ++i)
    enabled_[i] ? gl_.Enable(kCapabilities[i]) : gl_.Disable(kCapabilities[i]);
  gl_.BlendFuncSeparate(GLenum(blendSrcRgb_), GLenum(blendDstRgb_), GLenum(blendSrcAlpha_), GLenum(blendDstAlpha_));
  gl_.BlendEquationSeparate(GLenum(blendEquationRgb_), GLenum(blendEquationAlpha_));
  gl_.DepthMask(depthMask_);
  gl_.DepthFunc(GLenum(depthFunc_));
  gl_.CullFace(GLenum(cullFaceMode_));
  gl_.StencilFunc(GLenum(stencilFunc_), stencilRef_, GLuint(stencilValueMask_));
  gl_.StencilOp(GLenum(stencilFail_), GLenum(stencilDepthFail_), GLenum(stencilDepthPass_));
  gl_.StencilMask(GLuint(stencilWriteMask_));
  gl_.ColorMask(colorMask_[0], colorMask_[1], colorMask_[2], colorMask_[3]);
  gl_.ClearColor(clearColor_[0], clearColor_[1], clearColor_[2], clearColor_[3]);
  gl_.ClearDepth(clearDepth_);
  gl_.ClearStencil(clearStencil_);
  for (std::size_t i = 0; i < kPixelStore.size(); ++i) gl_.PixelStorei(kPixelStore[i], pixelStore_[i]);
}

}  // namespace aura
