#include <gtest/gtest.h>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/Processor.h"

namespace aura {
namespace {

Config tintConfig(const std::string& plugin, const std::string& color) {
  Config c;
  c.file = "plugin-test.cfg";
  c.display.width = 8;
  c.display.height = 4;
  c.renderer.framebuffer = "rgba32f";
  c.plugins = {plugin};
  c.viewports = {ViewportConfig{"default",
                                {ProcessorConfig{"opengl", {}, c.file, 3},
                                 ProcessorConfig{"tint", {{"color", color}}, c.file, 4}},
                                2}};
  return c;
}

std::string errorOf(const Config& c) {
  try {
    Environment env(c, "default");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Plugin, exampleLoadsFromConfigAndRunsInTheChain) {
  Environment env(tintConfig(AURA_TINT_PLUGIN, "0.5 0.25 1"), "default");
  ASSERT_EQ(env.GetViewport().Processors().size(), 2u);
  EXPECT_EQ(env.GetViewport().Processors()[1]->Name(), "tint");
  // A white wall fills the view: lit by the headlight it clamps to white.
  Scene scene;
  scene.GetCamera()->LookAt({0, 0, 3}, {0, 0, 0}, {0, 1, 0});
  auto wall = std::make_shared<Geometry>("wall");
  wall->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(-50, -50, -1, 50, 50, 0))));
  wall->SetAppearance(std::make_shared<Appearance>());
  wall->GetAppearance()->SetMaterial(Material{Color(1.0f), Color(0.0f), 1.0f});
  scene.AddGraph(wall);
  Frame frame(scene, env, env.Target());
  env.GetViewport().Run(frame);
  ASSERT_TRUE(frame.image.has_value());
  EXPECT_EQ(frame.image->At(3, 2), Color(0.5f, 0.25f, 1.0f, 1.0f));
}

TEST(Plugin, badParameterOfAPluginProcessorNamesItsTag) {
  EXPECT_EQ(errorOf(tintConfig(AURA_TINT_PLUGIN, "2 0 0")),
            "plugin-test.cfg:4: tint.color: bad value \"2 0 0\" (expected three numbers in [0, 1])");
}

TEST(Plugin, wrongApiVersionIsRefused) {
  const std::string path = AURA_TINT_WRONG_API_PLUGIN;
  EXPECT_EQ(errorOf(tintConfig(path, "1 1 1")),
            "plugin-test.cfg:0: Plugin.path: " + path +
                ": refused: built for processor API version 999, this Aura has " +
                std::to_string(kProcessorApiVersion));
}

TEST(Plugin, missingLibraryIsAnErrorNamingIt) {
  const std::string msg = errorOf(tintConfig("/nonexistent/libfoo.so", "1 1 1"));
  EXPECT_EQ(msg.rfind("plugin-test.cfg:0: Plugin.path: /nonexistent/libfoo.so: cannot load: ", 0), 0u) << msg;
}

TEST(Plugin, libraryWithoutTheEntryPointIsRefused) {
  const std::string path = AURA_LIBRARY;
  EXPECT_EQ(errorOf(tintConfig(path, "1 1 1")),
            "plugin-test.cfg:0: Plugin.path: " + path +
                ": not an Aura plugin (no aura_plugin_init; write AURA_PLUGIN from aura/sdk/Plugin.h)");
}

TEST(Plugin, unknownProcessorListsPluginProcessorsToo) {
  Config c = tintConfig(AURA_TINT_PLUGIN, "1 1 1");
  c.viewports[0].processors[1].name = "tnit";
  EXPECT_EQ(errorOf(c), "plugin-test.cfg:4: Processor.name: bad value \"tnit\" (expected a known processor: forward, opengl, present, receive, send_buffer, sort_last, tint, transmit)");
}

}  // namespace
}  // namespace aura
