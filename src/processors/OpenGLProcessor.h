// The opengl processor: draws the scene into the frame's render target.
#pragma once

#include <memory>

#include "aura/sdk/Processor.h"

namespace aura {

class SceneRenderer;

// Draws the frame's scene into its render target with a SceneRenderer
// (src/core/gl), cleared to <Renderer background>. No parameters.
// docs/processors/opengl.md gives the details.
class OpenGLProcessor final : public Processor {
 public:
  OpenGLProcessor();
  ~OpenGLProcessor() override;

 private:
  void doProcess(Frame& frame) override;

  std::unique_ptr<SceneRenderer> renderer_;  // created on the first frame
};

}  // namespace aura
