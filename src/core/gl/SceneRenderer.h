// Draws a scene into an OpenGL framebuffer: the renderer behind the opengl
// processor (docs/rendering.md).
#pragma once

#include <memory>

#include "aura/Config.h"

namespace aura {

class GLRenderTarget;
class RenderContext;
class Scene;

// Per frame: clears the target to transparent black, collects the scene
// (SceneItems), draws the opaque meshes (MeshRenderer), then the volumes
// back to front (the VolumeRenderer of <Renderer method>: RaycastRenderer
// or SliceRenderer). The GL copies of
// textures, transfer functions and meshes live in a GpuCache. The GL state
// it changes is restored after every frame (GLStateGuard).
class SceneRenderer {
 public:
  // Compiles the shaders in context, which must be current.
  explicit SceneRenderer(RenderContext& context);
  ~SceneRenderer();  // makes the context current to free the GL objects
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  RenderContext& Context() const { return context_; }
  // One frame of scene, seen by its camera, into target (a framebuffer of
  // the context), premultiplied over transparent black.
  void Render(Scene& scene, GLRenderTarget& target, const Config::Renderer& settings);

 private:
  struct Parts;  // the GL objects and the per-frame lists

  RenderContext& context_;
  std::unique_ptr<Parts> parts_;
};

}  // namespace aura
