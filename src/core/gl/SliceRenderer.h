// Volumes by view-aligned 3D-texture slicing on global slice planes
// (VolumeSlicer; shaders/slice.vert, slice.frag after volume.glsl).
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/gl/GL.h"
#include "core/gl/VolumeProgram.h"
#include "core/gl/VolumeRenderer.h"

namespace aura {

// Each volume's slices, planes a sample distance apart, are drawn from its
// back plane to its front one; the fragment shader rebuilds every sample
// from the pixel's ray, keeps it only inside the half-open box and weighs
// it by the distance to the next plane along that ray (docs/rendering.md). All slices of a frame go into one
// vertex buffer. RenderError for more than 2^20 slices through one volume.
// Needs its context current for every call, the destructor included.
class SliceRenderer final : public VolumeRenderer {
 public:
  // Makes the vertex array and binds it; programs compile on first use.
  explicit SliceRenderer(const GL& gl);
  ~SliceRenderer() override;
  SliceRenderer(const SliceRenderer&) = delete;
  SliceRenderer& operator=(const SliceRenderer&) = delete;

  void Draw(const View& view, const SceneItems& items, const Config::Renderer& settings) override;

 private:
  struct SliceVertex {
    glm::vec3 position;  // object space
    float plane;         // dot(d, p) of the slice's global plane, world units
  };
  struct Range {  // of one volume's vertices in vertices_
    GLint first = 0;
    GLsizei count = 0;
  };

  struct Uniforms {  // locations
    GLint mvp, spacing;
  };
  static Uniforms locate(const VolumeProgram& program);

  const GL& gl_;
  VolumePrograms<Uniforms> programs_;
  GLuint array_ = 0, buffer_ = 0;
  // Reused every frame, so steady-state frames allocate nothing here.
  std::vector<SliceVertex> vertices_;
  std::vector<Range> ranges_;  // one per volume, in the order of items.Volumes()
};

}  // namespace aura
