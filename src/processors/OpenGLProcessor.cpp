#include "processors/OpenGLProcessor.h"

#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/sdk/Frame.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"
#include "core/gl/RenderContext.h"
#include "core/gl/SceneRenderer.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {

OpenGLProcessor::OpenGLProcessor() = default;
OpenGLProcessor::~OpenGLProcessor() = default;

void OpenGLProcessor::doProcess(Frame& frame) {
  RenderContext& context = frame.environment.Context();
  if (renderer_ && &renderer_->Context() != &context) renderer_.reset();
  if (!renderer_) {
    context.MakeCurrent();
    renderer_ = std::make_unique<SceneRenderer>(context);
  }
  auto* target = dynamic_cast<GLRenderTarget*>(&frame.target);
  if (!target) throw RenderError("opengl: the frame's render target is not an OpenGL framebuffer");
  renderer_->Render(frame.scene, *target, frame.environment.GetConfig().renderer);
  // GL only queues the work. Profiling, wait for it here, so that the opengl
  // scope holds the render and readback only the copy (docs/performance.md).
  if (frame.environment.Performance().Enabled()) context.gl().Finish();
}

}  // namespace aura
