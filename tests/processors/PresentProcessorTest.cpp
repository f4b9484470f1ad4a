#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Image.h"
#include "aura/Scene.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

TEST(PresentProcessor, headlessWritesOnePngPerFrameNumber) {
  const std::string dir = test::TempDir("present");
  Config config = test::RenderConfig("rgba8", 8, 4);
  const float background[4] = {0.2f, 0.4f, 0.6f, 0.8f};
  std::copy(background, background + 4, config.renderer.background);
  config.display.output = dir + "/sub/frame_%03d.png";
  config.viewports = {ViewportConfig{
      "default", {ProcessorConfig{"opengl", {}, "", 0}, ProcessorConfig{"present", {}, "", 0}}, 0}};
  Environment env(config, "default");
  Scene scene;
  for (std::uint64_t number : {0u, 3u}) {
    Frame frame{scene, env, env.Target()};
    frame.number = number;
    env.GetViewport().Run(frame);
    ASSERT_TRUE(frame.image.has_value());
    EXPECT_EQ(frame.image->At(7, 3), Color(51, 102, 153, 204) / 255.0f);
  }
  const Image png = Image::ReadPng(dir + "/sub/frame_003.png");
  EXPECT_EQ(png.Width(), 8u);
  EXPECT_EQ(png.At(0, 0), Color(51, 102, 153, 204) / 255.0f);
  EXPECT_TRUE(std::filesystem::exists(dir + "/sub/frame_000.png"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/sub/frame_001.png"));
}

TEST(PresentProcessor, keepsAnImageAnEarlierProcessorSet) {
  const std::string dir = test::TempDir("present-image");
  Config config = test::RenderConfig("rgba8", 2, 2);
  config.display.output = dir + "/f%d.png";
  config.viewports = {ViewportConfig{"default", {ProcessorConfig{"present", {}, "", 0}}, 0}};
  Environment env(config, "default");
  Scene scene;
  Frame frame{scene, env, env.Target()};
  frame.image = Image(Image::Format::RGBA8, 2, 2);
  frame.image->Set(1, 0, Color(1, 0, 0, 1));
  env.GetViewport().Run(frame);
  EXPECT_EQ(Image::ReadPng(dir + "/f0.png").At(1, 0), Color(1, 0, 0, 1));
}

TEST(PresentProcessor, patternWithoutOneIntegerConversionIsConfigError) {
  Config config = test::RenderConfig("rgba8", 2, 2);
  config.display.output = "frames/%s.png";
  config.viewports = {ViewportConfig{"default", {ProcessorConfig{"present", {}, "", 0}}, 0}};
  try {
    Environment env(config, "default");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "aura.cfg:0: Display.output: bad value \"frames/%s.png\" (expected a file pattern with "
                 "exactly one integer conversion such as %04d)");
  }
}

}  // namespace
}  // namespace aura
