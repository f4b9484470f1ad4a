// With <Performance enabled="on">, the opengl scope holds the GPU's work:
// a read-back after it (send_buffer's "readback") costs only the copy.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/RenderTarget.h"
#include "core/perf/PerformanceMonitor.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

// The smallest value of each named column over the CSV's rows.
std::vector<double> columnMinima(const std::string& path, const std::vector<std::string>& names) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  std::vector<double> minima;
  for (const std::string& name : names) {
    if (rows.empty()) return {};
    const auto column = std::find(rows[0].begin(), rows[0].end(), name);
    if (column == rows[0].end()) return {};
    double least = std::numeric_limits<double>::infinity();
    const auto index = std::size_t(column - rows[0].begin());
    for (std::size_t r = 1; r < rows.size(); ++r) least = std::min(least, std::stod(rows[r].at(index)));
    minima.push_back(least);
  }
  return minima;
}

// A volume dense in samples and thin in opacity: every ray runs its full length.
void addHeavyVolume(Scene& scene) {
  scene.GetCamera()->LookAt({0, 0, 2}, {0, 0, 0}, {0, 1, 0});
  scene.GetCamera()->SetOrthographic(1.2f, 0.5f, 10.0f);
  auto texture = std::make_shared<Texture>(Texture::Format::R32F, 16, 16, 16);
  for (unsigned z = 0; z < 16; ++z)
    for (unsigned y = 0; y < 16; ++y)
      for (unsigned x = 0; x < 16; ++x) texture->Pixel(Color(float((x + y + z) % 7) / 6.0f), x, y, z);
  const Color c(0.8f, 0.6f, 0.4f, 0.002f);
  auto tf = std::make_shared<TransferFunction>(std::vector<TransferFunction::Point>{{0.0f, c}, {1.0f, c}}, true);
  auto cube = std::make_shared<VolumeCube>(Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f));
  cube->SetSampleDistance(1.0f / 256);
  auto geometry = std::make_shared<Geometry>("volume");
  geometry->AddShape(cube);
  geometry->SetAppearance(std::make_shared<Appearance>());
  geometry->GetAppearance()->AddTexture(texture);
  geometry->GetAppearance()->SetTransferFunction(tf);
  scene.AddGraph(geometry);
}

TEST(OpenGLProcessorProfile, renderTimeIsInTheOpenglScopeNotInTheReadback) {
  Config config = test::RenderConfig("rgba8", 64, 64);
  config.performance.enabled = true;
  config.performance.output = test::TempDir("OpenGLProcessorProfile") + "/perf-%s.csv";
  Environment env(config, "default");
  Scene scene;
  addHeavyVolume(scene);
  PerformanceMonitor& perf = env.Performance();
  // Frame 0 uploads the texture. The minima over the frames leave out any
  // scope that the machine's load stretched, which only ever adds time.
  for (std::uint64_t n = 0; n < 4; ++n) {
    perf.BeginFrame();
    Frame frame{scene, env, env.Target()};
    env.GetViewport().Run(frame);
    {
      const PerfScope scope(&perf, "readback");  // as send_buffer reads the frame
      EXPECT_EQ(env.Target().ReadColor().Width(), 64u);
    }
    perf.EndFrame(n);
  }
  perf.Flush();
  const std::vector<double> ms = columnMinima(perf.Path(), {"opengl_ms", "readback_ms"});
  ASSERT_EQ(ms.size(), 2u) << perf.Path();
  // 64^2 rays of 256 samples against a copy of 16 KB. Without the glFinish
  // the render shows up in readback_ms and opengl_ms is the time to queue it.
  EXPECT_GT(ms[0], 2.0 * ms[1]) << "opengl_ms " << ms[0] << ", readback_ms " << ms[1];
}

}  // namespace
}  // namespace aura
