// Draws a frame's meshes (shaders/mesh.vert, mesh.frag).
#pragma once

#include "core/gl/GL.h"
#include "core/gl/ShaderProgram.h"

namespace aura {

class GpuCache;
class SceneItems;
struct View;

// Meshes are opaque: depth writes on, depth clamp off, whatever the
// Appearance's blending. Shading is Blinn-Phong per fragment in world
// space, two-sided, with the Material and the frame's lights, clamped to
// [0, 1], alpha 1. Needs its context current for every call.
class MeshRenderer {
 public:
  explicit MeshRenderer(const GL& gl);  // compiles the mesh program

  // Draws items.Meshes() with the depth test as the caller set it; leaves
  // the mesh program and the last mesh's vertex array bound.
  void Draw(const View& view, const SceneItems& items, GpuCache& cache);

 private:
  const GL& gl_;
  ShaderProgram program_;
  struct Uniforms {  // locations
    GLint mvp, model, normalMatrix, orthographic, eye, viewDirection, diffuse, specular, shininess, lightCount,
        lightPosition, lightColor, lightAmbient;
  } u_{};
};

}  // namespace aura
