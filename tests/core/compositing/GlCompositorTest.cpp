// The GL compositor against the CPU one: every format, side and kind of
// region, and the GL state it must leave as it found it.
#include "core/compositing/GlCompositor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "aura/Config.h"
#include "aura/Error.h"
#include "core/compositing/CpuCompositor.h"
#include "core/gl/RenderContext.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

// Premultiplied pixels, fully transparent and opaque ones mixed in; for
// RGBA8 also a few whose colour exceeds alpha, which both saturate.
Image randomImage(Image::Format format, unsigned w, unsigned h, std::mt19937& rng) {
  Image image(format, w, h);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (unsigned y = 0; y < h; ++y)
    for (unsigned x = 0; x < w; ++x) {
      const unsigned kind = rng() % 10;
      const float a = kind == 0 ? 0.0f : kind == 1 ? 1.0f : u(rng);
      const float scale = kind == 2 && format == Image::Format::RGBA8 ? 1.0f : a;
      image.Set(x, y, Color(scale * u(rng), scale * u(rng), scale * u(rng), a));
    }
  return image;
}

// Largest channel difference: in steps of 1/255 for RGBA8, as values for float.
double maxDifference(const Image& a, const Image& b) {
  double m = 0.0;
  if (a.GetFormat() == Image::Format::RGBA8) {
    for (std::size_t i = 0; i < a.ByteSize(); ++i)
      m = std::max(m, std::abs(double(std::to_integer<int>(a.Data()[i])) - std::to_integer<int>(b.Data()[i])));
    return m;
  }
  const auto* pa = reinterpret_cast<const float*>(a.Data());
  const auto* pb = reinterpret_cast<const float*>(b.Data());
  for (std::size_t i = 0; i < a.ByteSize() / sizeof(float); ++i) m = std::max(m, std::abs(double(pa[i]) - pb[i]));
  return m;
}

TEST(GlCompositor, agreesWithTheCpuCompositorInEveryFormatSideAndRegion) {
  auto context = test::HeadlessContext();
  const GlCompositor gl(*context);
  const CpuCompositor cpu;
  std::mt19937 rng(41);
  // One compositor throughout: its framebuffer grows and changes format.
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F, Image::Format::RGBA8})
    for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{64u, 48u}, std::pair{13u, 61u}})
      for (const Side side : {Side::Front, Side::Behind}) {
        // The whole image, whole rows, and an inner rectangle (packed rows).
        for (const Region region : {Region{0, 0, w, h}, Region{0, h / 3, w, h - h / 3},
                                    Region{w / 4, h / 4, std::max(1u, w / 2), std::max(1u, h / 2)}}) {
          const Image base = randomImage(format, w, h, rng);
          const Image incoming = randomImage(format, region.w, region.h, rng);
          const std::span bytes(incoming.Data(), incoming.ByteSize());
          Image viaGl = base, viaCpu = base;
          gl.Over(viaGl, region, bytes, side);
          cpu.Over(viaCpu, region, bytes, side);
          const double d = maxDifference(viaGl, viaCpu);
          const std::string what = (format == Image::Format::RGBA8 ? "RGBA8 " : "RGBA32F ") + std::to_string(w) +
                                   "x" + std::to_string(h) + " region " + region.ToString() +
                                   (side == Side::Front ? " front" : " behind");
          if (format == Image::Format::RGBA8)
            EXPECT_LE(d, 1.0) << what;
          else
            EXPECT_LE(d, 1e-6) << what;
          // Outside the region nothing changed, bit for bit.
          Image outside = viaGl;
          PasteRegion(CopyRegion(base, region), region, outside);
          EXPECT_EQ(std::memcmp(outside.Data(), base.Data(), base.ByteSize()), 0) << what;
        }
      }
}

TEST(GlCompositor, leavesTheContextsStateAsItFoundIt) {
  auto context = test::HeadlessContext();
  const GL& gl = context->gl();
  const auto& target = static_cast<GLRenderTarget&>(context->Target());
  gl.BindFramebuffer(GL_FRAMEBUFFER, target.Framebuffer());
  gl.Enable(GL_BLEND);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE, GL_ZERO, GL_DST_ALPHA);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_GREATER);
  gl.DepthMask(GL_FALSE);
  gl.ColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
  gl.StencilFunc(GL_NOTEQUAL, 3, 7);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 8);

  const GlCompositor compositor(*context);
  Image image(Image::Format::RGBA8, 5, 3);
  const Image incoming(Image::Format::RGBA8, 5, 3);
  compositor.Over(image, FullRegion(image), std::span(incoming.Data(), incoming.ByteSize()), Side::Front);

  GLint value = 0;
  gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &value);
  EXPECT_EQ(GLuint(value), target.Framebuffer());
  gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &value);
  EXPECT_EQ(GLuint(value), target.Framebuffer());
  EXPECT_TRUE(gl.IsEnabled(GL_BLEND));
  gl.GetIntegerv(GL_BLEND_SRC_RGB, &value);
  EXPECT_EQ(value, GL_SRC_ALPHA);
  gl.GetIntegerv(GL_BLEND_DST_ALPHA, &value);
  EXPECT_EQ(value, GL_DST_ALPHA);
  EXPECT_TRUE(gl.IsEnabled(GL_DEPTH_TEST));
  EXPECT_FALSE(gl.IsEnabled(GL_STENCIL_TEST));
  gl.GetIntegerv(GL_DEPTH_FUNC, &value);
  EXPECT_EQ(value, GL_GREATER);
  GLboolean mask[4] = {};
  gl.GetBooleanv(GL_DEPTH_WRITEMASK, mask);
  EXPECT_EQ(mask[0], GL_FALSE);
  gl.GetBooleanv(GL_COLOR_WRITEMASK, mask);
  EXPECT_EQ(mask[1], GL_FALSE);
  EXPECT_EQ(mask[2], GL_TRUE);
  gl.GetIntegerv(GL_STENCIL_FUNC, &value);
  EXPECT_EQ(value, GL_NOTEQUAL);
  gl.GetIntegerv(GL_STENCIL_VALUE_MASK, &value);
  EXPECT_EQ(value, 7);
  gl.GetIntegerv(GL_UNPACK_ALIGNMENT, &value);
  EXPECT_EQ(value, 8);
  EXPECT_EQ(gl.GetError(), GLenum(GL_NO_ERROR));
}

TEST(GlCompositor, straightAlphaIsCpuOnly) {
  auto context = test::HeadlessContext();
  try {
    GlCompositor compositor(*context, AlphaMode::Straight);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "aura::GlCompositor: straight alpha (thesis eq. 4.4) is CPU-only: it divides by the new alpha per "
                 "pixel, which GL blending cannot; use a CpuCompositor");
  }
}

TEST(GlCompositor, createCompositorFollowsComposeAndPremultiplied) {
  auto context = test::HeadlessContext();
  Config config;
  EXPECT_NE(dynamic_cast<CpuCompositor*>(CreateCompositor(config, nullptr).get()), nullptr);
  config.sortLast.premultiplied = false;
  auto straight = CreateCompositor(config, nullptr);
  ASSERT_NE(dynamic_cast<CpuCompositor*>(straight.get()), nullptr);
  EXPECT_EQ(static_cast<CpuCompositor&>(*straight).Mode(), AlphaMode::Straight);
  config.sortLast.compose = "gl";
  config.file = "my.cfg";
  try {
    CreateCompositor(config, context.get());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "my.cfg:0: SortLast.compose: bad value \"gl\" (expected cpu when premultiplied=\"off\": straight "
                 "alpha (thesis eq. 4.4) divides per pixel, which GL blending cannot)");
  }
  config.sortLast.premultiplied = true;
  EXPECT_NE(dynamic_cast<GlCompositor*>(CreateCompositor(config, context.get()).get()), nullptr);
}

}  // namespace
}  // namespace aura
