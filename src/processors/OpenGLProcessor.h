// The renderer: draws the scene into the frame's render target.
#pragma once

#include <memory>

#include "aura/sdk/Processor.h"

namespace aura {

// Clears the target to <Renderer background>, draws the opaque meshes with
// Blinn-Phong lighting, then every volume by view-aligned 3D-texture slicing
// on global slice planes, back to front with premultiplied "over". Textures
// and transfer functions are uploaded once and again only when they change.
// No parameters. docs/processors/opengl.md gives the details.
class OpenGLProcessor final : public Processor {
 public:
  OpenGLProcessor();
  ~OpenGLProcessor() override;

 private:
  void doProcess(Frame& frame) override;

  class Renderer;  // GL objects and caches, created on the first frame
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace aura
