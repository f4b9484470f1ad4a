#include <gtest/gtest.h>

#include <vector>

#include "aura/Error.h"
#include "core/gl/GL.h"
#include "core/gl/GLStateGuard.h"
#include "core/gl/RenderContext.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

struct Names {
  GLuint framebuffers[2] = {}, textures[3] = {}, buffer = 0;
};

// Two clearly different states: variant 0 and variant 1.
void setState(const GL& gl, const Names& n, int v) {
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, n.framebuffers[v]);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, n.framebuffers[1 - v]);
  gl.Viewport(v, 2 * v, 3 + v, 4 + v);
  gl.BindBuffer(GL_ARRAY_BUFFER, v ? n.buffer : 0);
  gl.ActiveTexture(GL_TEXTURE1);
  gl.BindTexture(GL_TEXTURE_3D, v ? 0 : n.textures[0]);
  gl.BindTexture(GL_TEXTURE_2D, v ? n.textures[1] : 0);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_1D, v ? n.textures[2] : 0);
  gl.ActiveTexture(v ? GL_TEXTURE0 : GL_TEXTURE1);
  for (GLenum cap : {GL_BLEND, GL_DEPTH_CLAMP, GL_STENCIL_TEST}) v ? gl.Enable(cap) : gl.Disable(cap);
  for (GLenum cap : {GL_DEPTH_TEST, GL_CULL_FACE, GL_SCISSOR_TEST, GL_DITHER}) v ? gl.Disable(cap) : gl.Enable(cap);
  gl.BlendFuncSeparate(v ? GL_ONE : GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, v ? GL_ZERO : GL_ONE);
  gl.BlendEquationSeparate(v ? GL_FUNC_ADD : GL_MAX, v ? GL_MIN : GL_FUNC_ADD);
  gl.DepthMask(v ? GL_FALSE : GL_TRUE);
  gl.DepthFunc(v ? GL_GEQUAL : GL_LESS);
  gl.StencilFunc(v ? GL_EQUAL : GL_ALWAYS, 1 + v, v ? 0x0f : 0xff);
  gl.StencilOp(v ? GL_KEEP : GL_REPLACE, v ? GL_INCR : GL_KEEP, v ? GL_INVERT : GL_ZERO);
  gl.StencilMask(v ? 0x3c : 0xff);
  gl.ColorMask(GLboolean(v), GL_TRUE, GLboolean(1 - v), GL_FALSE);
  gl.ClearColor(0.25f * float(v), 0.5f, 0.75f, 1.0f - 0.5f * float(v));
  gl.ClearDepth(v ? 0.25 : 1.0);
  gl.ClearStencil(3 * v);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, v ? 1 : 4);
  gl.PixelStorei(GL_PACK_ALIGNMENT, v ? 2 : 8);
  gl.PixelStorei(GL_UNPACK_ROW_LENGTH, 5 * v);
  gl.PixelStorei(GL_PACK_ROW_LENGTH, 7 * v);
}

// What setState sets, as the context reports it.
std::vector<double> readState(const GL& gl) {
  std::vector<double> s;
  const auto integers = [&](GLenum query, int count) {
    GLint v[4] = {};
    gl.GetIntegerv(query, v);
    s.insert(s.end(), v, v + count);
  };
  for (GLenum q : {GL_DRAW_FRAMEBUFFER_BINDING, GL_READ_FRAMEBUFFER_BINDING, GL_ARRAY_BUFFER_BINDING,
                   GL_ACTIVE_TEXTURE, GL_BLEND_SRC_RGB, GL_BLEND_DST_RGB, GL_BLEND_SRC_ALPHA, GL_BLEND_DST_ALPHA,
                   GL_BLEND_EQUATION_RGB, GL_BLEND_EQUATION_ALPHA, GL_DEPTH_FUNC, GL_STENCIL_FUNC, GL_STENCIL_REF,
                   GL_STENCIL_VALUE_MASK, GL_STENCIL_FAIL, GL_STENCIL_PASS_DEPTH_FAIL, GL_STENCIL_PASS_DEPTH_PASS,
                   GL_STENCIL_WRITEMASK, GL_STENCIL_CLEAR_VALUE, GL_UNPACK_ALIGNMENT, GL_PACK_ALIGNMENT,
                   GL_UNPACK_ROW_LENGTH, GL_PACK_ROW_LENGTH})
    integers(q, 1);
  integers(GL_VIEWPORT, 4);
  GLint active = 0;
  gl.GetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (GLenum unit : {GL_TEXTURE0, GL_TEXTURE1}) {
    gl.ActiveTexture(unit);
    for (GLenum q : {GL_TEXTURE_BINDING_1D, GL_TEXTURE_BINDING_2D, GL_TEXTURE_BINDING_3D}) integers(q, 1);
  }
  gl.ActiveTexture(GLenum(active));
  for (GLenum cap : {GL_BLEND, GL_DEPTH_TEST, GL_DEPTH_CLAMP, GL_CULL_FACE, GL_SCISSOR_TEST, GL_STENCIL_TEST,
                     GL_DITHER})
    s.push_back(gl.IsEnabled(cap));
  GLboolean b[4] = {};
  gl.GetBooleanv(GL_DEPTH_WRITEMASK, b);
  s.push_back(b[0]);
  gl.GetBooleanv(GL_COLOR_WRITEMASK, b);
  s.insert(s.end(), b, b + 4);
  GLfloat f[4] = {};
  gl.GetFloatv(GL_COLOR_CLEAR_VALUE, f);
  s.insert(s.end(), f, f + 4);
  gl.GetFloatv(GL_DEPTH_CLEAR_VALUE, f);
  s.push_back(f[0]);
  return s;
}

TEST(GLStateGuard, restoresTheStateItSaved) {
  auto ctx = test::HeadlessContext();
  const GL& gl = ctx->gl();
  Names n;
  gl.GenFramebuffers(2, n.framebuffers);
  gl.GenTextures(3, n.textures);
  gl.GenBuffers(1, &n.buffer);
  for (int saved : {0, 1}) {
    SCOPED_TRACE(saved);
    setState(gl, n, saved);
    const std::vector<double> before = readState(gl);
    {
      GLStateGuard guard(gl, 2);
      setState(gl, n, 1 - saved);
      ASSERT_NE(readState(gl), before);  // the two states differ in what is read
    }
    EXPECT_EQ(readState(gl), before);
    EXPECT_EQ(gl.GetError(), GLenum(GL_NO_ERROR));
  }
  gl.DeleteBuffers(1, &n.buffer);
  gl.DeleteTextures(3, n.textures);
  gl.DeleteFramebuffers(2, n.framebuffers);
}

TEST(GLStateGuard, moreTextureUnitsThanItKeepsIsAUsageError) {
  auto ctx = test::HeadlessContext();
  try {
    GLStateGuard guard(ctx->gl(), GLStateGuard::kMaxTextureUnits + 1);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::GLStateGuard::GLStateGuard(): 9 texture units, at most 8");
  }
}

}  // namespace
}  // namespace aura
