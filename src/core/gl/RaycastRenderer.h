// Volumes by GPU ray casting (shaders/raycast.vert, raycast.frag after
// volume.glsl): one pass per volume over the back faces of its box.
#pragma once

#include "core/gl/GL.h"
#include "core/gl/VolumeProgram.h"
#include "core/gl/VolumeRenderer.h"

namespace aura {

// Each pixel's ray samples at the global parameters t = k x step, keeps the
// samples inside the half-open box, stops at the meshes' depth and at
// <Renderer earlyTermination>, and jumps over blocks that the transfer
// function leaves clear (<Renderer emptySpaceSkipping>; exact: the skipped
// segments add nothing). Needs its context current for every call, the
// destructor included.
class RaycastRenderer final : public VolumeRenderer {
 public:
  explicit RaycastRenderer(const GL& gl);  // makes the box and depth copy; programs compile on first use
  ~RaycastRenderer() override;
  RaycastRenderer(const RaycastRenderer&) = delete;
  RaycastRenderer& operator=(const RaycastRenderer&) = delete;

  void Draw(const View& view, const SceneItems& items, const Config::Renderer& settings) override;

 private:
  void copyDepth(GLsizei width, GLsizei height);

  struct Uniforms {  // locations
    GLint mvp, depthRange, step, termination, skipping, jitter, refinement, blockScale, meshDepth;
  };
  static Uniforms locate(const VolumeProgram& program);

  const GL& gl_;
  VolumePrograms<Uniforms> programs_;
  GLuint array_ = 0, buffer_ = 0, depth_ = 0;
  GLsizei depthWidth_ = 0, depthHeight_ = 0;
};

}  // namespace aura
