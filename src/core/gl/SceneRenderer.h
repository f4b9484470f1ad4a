// Draws a scene into an OpenGL framebuffer: the renderer behind the opengl
// processor (docs/rendering.md).
#pragma once

#include <memory>

#include "aura/Config.h"

namespace aura {

class GLRenderTarget;
class RenderContext;
class Scene;

// Clears the target to the background, draws the opaque meshes with
// Blinn-Phong lighting, then every volume by view-aligned 3D-texture slicing
// on global slice planes, back to front with premultiplied "over". Textures
// and transfer functions are uploaded once and again only when they change.
// The GL state it changes is restored after every frame.
class SceneRenderer {
 public:
  // Compiles the shaders in context, which must be current.
  explicit SceneRenderer(RenderContext& context);
  ~SceneRenderer();  // makes the context current to free the GL objects
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  RenderContext& Context() const;
  // One frame of scene, seen by its camera, into target (a framebuffer of
  // the context), cleared to settings.background.
  void Render(Scene& scene, GLRenderTarget& target, const Config::Renderer& settings);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aura
