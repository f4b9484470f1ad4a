// Single-frame render time of the CT head (data/ct-head.mhd from
// scripts/setup.sh) by 3D-texture slicing, headless, per image size and
// framebuffer format. Each iteration renders one orbit frame and waits for
// GL to finish (glFinish), so the time is the whole frame's rasterization.
//   build/bench/aura-bench-render --benchmark_repetitions=1 --benchmark_min_time=3
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Viewport.h"
#include "aura/Volume.h"
#include "aura/sdk/Frame.h"
#include "core/gl/RenderContext.h"
#include "core/gl/GL.h"

namespace {

const char* const kFormats[] = {"rgba8", "rgba16f", "rgba32f"};

void renderCtHead(benchmark::State& state) {
  const std::string path = std::string(AURA_SOURCE_DIR) + "/data/ct-head.mhd";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("data/ct-head.mhd missing: run scripts/setup.sh");
    return;
  }
  aura::Config config;
  config.display.width = config.display.height = unsigned(state.range(0));
  config.renderer.framebuffer = kFormats[state.range(1)];
  config.viewports = {aura::ViewportConfig{"default", {aura::ProcessorConfig{"opengl", {}, "", 0}}, 0}};
  aura::Environment env(config, "default");

  aura::Scene scene;
  auto texture = aura::LoadTexture(path);
  auto volume = std::make_shared<aura::Geometry>("head");
  volume->AddShape(std::make_shared<aura::VolumeCube>(aura::VolumeBox(*texture, 2.0f)));
  volume->SetAppearance(std::make_shared<aura::Appearance>());
  volume->GetAppearance()->AddTexture(texture);
  volume->GetAppearance()->SetTransferFunction(
      std::make_shared<aura::TransferFunction>(aura::TransferFunctionPreset("ct-bone")));
  scene.AddGraph(volume);
  scene.GetCamera()->SetPerspective(0.6f, 0.1f, 20.0f);

  float angle = 0.0f;
  for (auto _ : state) {
    angle += 0.1f;
    scene.GetCamera()->LookAt({3.5f * std::sin(angle), -3.5f * std::cos(angle), 0.9f}, glm::vec3(0.0f),
                              {0.0f, 0.0f, 1.0f});
    aura::Frame frame(scene, env, env.Target());
    env.GetViewport().Run(frame);
    env.Context().gl().Finish();
  }
  state.SetLabel(std::string(kFormats[state.range(1)]) + ", 256 slices, " + env.Context().Description());
}

BENCHMARK(renderCtHead)
    ->ArgsProduct({{256, 512, 1024}, {0, 1, 2}})
    ->ArgNames({"size", "format"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
