#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <regex>

#include "aura/Error.h"
#include "aura/sdk/RenderTarget.h"
#include "core/gl/RenderContext.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"

namespace aura {
namespace {

Config contextConfig(const std::string& context, const std::string& framebuffer = "rgba8") {
  Config config;
  config.renderer.context = context;
  config.renderer.framebuffer = framebuffer;
  config.display.width = 7;  // prime sizes catch row-padding mistakes
  config.display.height = 5;
  return config;
}

// The "OpenGL <major>.<minor>" in a Description().
std::pair<int, int> versionIn(const std::string& description) {
  std::smatch m;
  if (!std::regex_search(description, m, std::regex("OpenGL ([0-9]+)\\.([0-9]+)"))) return {0, 0};
  return {std::stoi(m[1]), std::stoi(m[2])};
}

void clearTarget(RenderContext& context, const float color[4]) {
  const GL& gl = context.gl();
  gl.BindFramebuffer(GL_FRAMEBUFFER, static_cast<GLRenderTarget&>(context.Target()).Framebuffer());
  gl.ClearColor(color[0], color[1], color[2], color[3]);
  gl.ClearDepth(1.0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
}

class RenderContextHeadless : public ::testing::TestWithParam<std::string> {};

TEST_P(RenderContextHeadless, createsCompatibilityContextOfAtLeast33) {
  auto context = RenderContext::Create(contextConfig(GetParam()));
  const std::string description = context->Description();
  EXPECT_EQ(description.rfind(GetParam(), 0), 0u) << description;
  const auto [major, minor] = versionIn(description);
  EXPECT_TRUE(major > 3 || (major == 3 && minor >= 3)) << description;
  GLint mask = 0;
  context->gl().GetIntegerv(GL_CONTEXT_PROFILE_MASK, &mask);
  EXPECT_NE(mask & GL_CONTEXT_COMPATIBILITY_PROFILE_BIT, 0) << description;
}

TEST_P(RenderContextHeadless, clearedTargetReadsBackExactlyInEveryFormat) {
  // Values every format stores exactly: k/255 for rgba8, short binary fractions for the float formats.
  const float bytes[4] = {51 / 255.0f, 102 / 255.0f, 153 / 255.0f, 204 / 255.0f};
  const float floats[4] = {0.25f, 0.5f, 0.125f, 0.75f};
  for (const char* format : {"rgba8", "rgba16f", "rgba32f"}) {
    SCOPED_TRACE(format);
    auto context = RenderContext::Create(contextConfig(GetParam(), format));
    RenderTarget& target = context->Target();
    ASSERT_EQ(target.Width(), 7u);
    ASSERT_EQ(target.Height(), 5u);
    EXPECT_EQ(target.GetFormat(), ParseRenderTargetFormat(format));
    const bool isBytes = std::strcmp(format, "rgba8") == 0;
    clearTarget(*context, isBytes ? bytes : floats);
    const Image image = target.ReadColor();
    ASSERT_EQ(image.GetFormat(), isBytes ? Image::Format::RGBA8 : Image::Format::RGBA32F);
    ASSERT_EQ(image.Width(), 7u);
    ASSERT_EQ(image.Height(), 5u);
    for (unsigned y = 0; y < 5; ++y)
      for (unsigned x = 0; x < 7; ++x) {
        const Color c = image.At(x, y);
        for (int i = 0; i < 4; ++i)
          ASSERT_EQ(c[i], isBytes ? bytes[i] : floats[i]) << x << "," << y << " " << i;
      }
  }
}

TEST_P(RenderContextHeadless, depthOfClearedTargetIsOne) {
  auto context = RenderContext::Create(contextConfig(GetParam()));
  const float black[4] = {0, 0, 0, 0};
  clearTarget(*context, black);
  const std::vector<float> depth = context->Target().ReadDepth();
  ASSERT_EQ(depth.size(), 35u);
  for (float d : depth) EXPECT_EQ(d, 1.0f);
}

TEST_P(RenderContextHeadless, twoContextsKeepTheirOwnTargets) {
  auto a = RenderContext::Create(contextConfig(GetParam(), "rgba32f"));
  auto b = RenderContext::Create(contextConfig(GetParam(), "rgba32f"));
  const float red[4] = {1, 0, 0, 1}, green[4] = {0, 1, 0, 1};
  a->MakeCurrent();
  clearTarget(*a, red);
  b->MakeCurrent();
  clearTarget(*b, green);
  a->MakeCurrent();
  EXPECT_EQ(a->Target().ReadColor().At(3, 2), Color(1, 0, 0, 1));
  b->MakeCurrent();
  EXPECT_EQ(b->Target().ReadColor().At(3, 2), Color(0, 1, 0, 1));
}

INSTANTIATE_TEST_SUITE_P(Headless, RenderContextHeadless, ::testing::Values("osmesa", "egl"),
                         [](const auto& info) { return info.param; });

void dummyFunction() {}

// Resolves every name but one.
GLProc allButBlit(const char* name) {
  return std::strcmp(name, "glBlitFramebuffer") == 0 ? nullptr : &dummyFunction;
}

TEST(RenderContext, functionThatDoesNotLoadIsRenderErrorNamingIt) {
  GL gl;
  try {
    LoadGL(gl, &allButBlit, "test");
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_STREQ(e.what(), "test: OpenGL function glBlitFramebuffer is not available");
  }
  EXPECT_NE(gl.Clear, nullptr);
}

TEST(RenderContext, unknownContextNameIsConfigErrorListingTheKnownOnes) {
  try {
    RenderContext::Create(contextConfig("vulkan"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.Key(), "Renderer.context");
    EXPECT_EQ(e.Value(), "vulkan");
    EXPECT_STREQ(e.what(),
                 "aura.cfg:0: Renderer.context: bad value \"vulkan\" (expected one of: osmesa, egl, glfw)");
  }
}

TEST(RenderContext, unknownFramebufferFormatIsConfigError) {
  try {
    RenderContext::Create(contextConfig("osmesa", "rgb565"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(
        e.what(),
        "aura.cfg:0: Renderer.framebuffer: bad value \"rgb565\" (expected one of: rgba8, rgba16f, rgba32f)");
  }
}

TEST(RenderContext, oversizedTargetIsRenderErrorNamingTheLimit) {
  Config config = contextConfig("osmesa");
  config.display.width = 1u << 20;
  try {
    RenderContext::Create(config);
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_TRUE(std::regex_match(e.what(), std::regex("render target: 1048576x5 is outside 1\\.\\.[0-9]+ "
                                                      "\\(GL_MAX_RENDERBUFFER_SIZE\\)")))
        << e.what();
  }
}

TEST(RenderContext, glfwWithoutDisplayIsRenderError) {
  if (std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY")) GTEST_SKIP() << "a display is available";
  try {
    RenderContext::Create(contextConfig("glfw"));
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("glfw: cannot create a window (no DISPLAY?): ", 0), 0u) << e.what();
  }
}

TEST(RenderContext, glfwWindowPresentsAndPolls) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no DISPLAY";
  auto context = RenderContext::Create(contextConfig("glfw", "rgba32f"));
  EXPECT_EQ(context->Description().rfind("glfw: ", 0), 0u);
  Image image(Image::Format::RGBA32F, 7, 5);
  image.Set(1, 1, Color(1, 0.5f, 0, 1));
  context->Present(image);
  EXPECT_FALSE(context->ShouldClose());
  context->PollEvents();
  const float blue[4] = {0, 0, 1, 1};
  clearTarget(*context, blue);
  EXPECT_EQ(context->Target().ReadColor().At(0, 0), Color(0, 0, 1, 1));
}

}  // namespace
}  // namespace aura
