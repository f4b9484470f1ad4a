// What one frame draws, collected in one pass over the scene: its lights,
// its meshes and its volumes, each with its world matrix.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "aura/Appearance.h"
#include "aura/Config.h"
#include "core/gl/GL.h"

namespace aura {

class GpuCache;
class Scene;
class Shape;
class Texture;
class TransferFunction;
class VolumeCube;
struct View;

// The lights of a frame, as the shaders' uniform arrays take them.
struct LightList {
  static constexpr unsigned kMaxLights = 8;  // the size of the shaders' light arrays

  std::array<glm::vec4, kMaxLights> positions;  // world; w = 0: directional, towards xyz
  std::array<glm::vec3, kMaxLights> colors;
  std::array<float, kMaxLights> ambients;
  GLint count = 0;

  void Add(const glm::vec4& position, const glm::vec3& color, float ambient);  // ignored once full
  // Sets the bound program's uLightCount, uLightPosition, uLightColor and
  // uLightAmbient, at these locations.
  void Upload(const GL& gl, GLint countAt, GLint positionsAt, GLint colorsAt, GLint ambientsAt) const;
};

struct MeshItem {
  std::shared_ptr<Shape> mesh;  // a Mesh
  glm::mat4 model;
  Material material;  // the Appearance's, or the default without one
};

struct VolumeItem {
  const VolumeCube* cube;
  glm::mat4 model;
  const Texture* texture;
  const TransferFunction* transfer;
  GLuint textureId = 0;        // GpuCache::Texture3D
  GLuint transferId = 0;       // GpuCache::TransferTable
  GLuint preIntegratedId = 0;  // GpuCache::PreIntegratedTable, with Renderer preIntegration
  GLuint blockId = 0;          // GpuCache::BlockTexture, with ray casting and emptySpaceSkipping
  // Sampling (core/scene/Sampling.h): the same on every brick of a volume.
  float sampleDistance = 0;  // object units
  float opacityUnit = 0;     // object units
  float step = 0;            // world distance between samples: sampleDistance x ModelScale(model)
  float distance = 0;        // of the box centre from the eye
};

// Reused from frame to frame, so steady-state frames allocate nothing.
class SceneItems {
 public:
  SceneItems();

  // Traverses scene: its Light nodes (the first kMaxLights; without any, a
  // white headlight along the view direction with ambient 0.2), its Mesh
  // shapes, and its VolumeCube shapes whose Appearance's first texture is
  // 3D, uploaded through cache (no transfer function: the normalized
  // grayscale preset) with the tables that settings' method needs, and
  // their sampling resolved from settings. Volumes are ordered back to
  // front: farthest box centre from the eye first.
  void Collect(Scene& scene, const View& view, GpuCache& cache, const Config::Renderer& settings);

  const LightList& Lights() const { return lights_; }
  const std::vector<MeshItem>& Meshes() const { return meshes_; }
  const std::vector<VolumeItem>& Volumes() const { return volumes_; }

 private:
  std::shared_ptr<TransferFunction> defaultTransfer_;
  LightList lights_;
  std::vector<MeshItem> meshes_;
  std::vector<VolumeItem> volumes_;
};

}  // namespace aura
