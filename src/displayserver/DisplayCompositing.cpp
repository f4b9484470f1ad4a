#include "displayserver/DisplayCompositing.h"

#include <algorithm>
#include <chrono>

#include "core/compositing/GlCompositor.h"
#include "displayserver/StencilCompositor.h"

namespace aura {
namespace {

// Frames in flight at once: the master keeps at most framesInFlight, and a
// few more cover ranks that are a frame ahead of the others.
constexpr std::size_t kMinFramesInFlight = 8;

}  // namespace

GlCompositing::GlCompositing(const Config& config) {
  const StrategyInfo* mode = FindStrategy(config.sortLast.mode);
  const bool byDepth = mode && mode->needsDepth, glBlend = config.sortLast.compose == "gl";
  if (!byDepth && !glBlend) return;
  Config headless = config;
  if (headless.renderer.context == "glfw") headless.renderer.context = "osmesa";
  context = RenderContext::Create(headless);
  if (glBlend) blend = CreateCompositor(config, context.get());
  if (byDepth) depth = std::make_unique<StencilCompositor>(*context);
}

FrameAssembly::Options AssemblyOptions(const Config& config, std::uint32_t expect, const GlCompositing& gl) {
  FrameAssembly::Options o;
  o.compositor = gl.blend.get();
  o.depthCompositor = gl.depth.get();
  o.timeout = std::chrono::milliseconds(config.server.timeoutMs);
  o.maxInFlight = std::max<std::size_t>(kMinFramesInFlight, 2 * std::size_t(config.server.framesInFlight));
  o.expectWorldSize = expect;
  o.alpha = config.sortLast.premultiplied ? AlphaMode::Premultiplied : AlphaMode::Straight;
  const float* bg = config.renderer.background;
  o.background = Color(bg[0], bg[1], bg[2], bg[3]);
  return o;
}

}  // namespace aura
