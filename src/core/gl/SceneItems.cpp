#include "core/gl/SceneItems.h"

#include <algorithm>
#include <glm/gtc/type_ptr.hpp>

#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Shape.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/gl/GpuCache.h"
#include "core/gl/View.h"
#include "core/scene/Sampling.h"

namespace aura {

void LightList::Add(const glm::vec4& position, const glm::vec3& color, float ambient) {
  if (count == GLint(kMaxLights)) return;
  const auto i = std::size_t(count++);
  positions[i] = position;
  colors[i] = color;
  ambients[i] = ambient;
}

void LightList::Upload(const GL& gl, GLint countAt, GLint positionsAt, GLint colorsAt, GLint ambientsAt) const {
  gl.Uniform1i(countAt, count);
  gl.Uniform4fv(positionsAt, count, glm::value_ptr(positions[0]));
  gl.Uniform3fv(colorsAt, count, glm::value_ptr(colors[0]));
  gl.Uniform1fv(ambientsAt, count, ambients.data());
}

SceneItems::SceneItems() : defaultTransfer_(std::make_shared<TransferFunction>(TransferFunctionPreset("grayscale"))) {
  defaultTransfer_->SetNormalized(true);
}

void SceneItems::Collect(Scene& scene, const View& view, GpuCache& cache, const Config::Renderer& settings) {
  const SamplingSettings sampling{settings.sampling, settings.slices};
  lights_.count = 0;
  meshes_.clear();
  volumes_.clear();
  Traverse(scene, [&](Node& node, const glm::mat4& world) {
    if (node.Type() == NodeType::Light) {
      const auto& light = static_cast<const Light&>(node);
      lights_.Add(world * light.Position(), glm::vec3(light.GetColor()), light.Ambient());
      return;
    }
    if (node.Type() != NodeType::Geometry) return;
    const auto& geometry = static_cast<const Geometry&>(node);
    const Appearance* appearance = geometry.GetAppearance().get();
    for (const auto& shape : geometry.Shapes()) {
      if (!shape) continue;
      if (shape->GetKind() == Shape::Kind::Mesh) {
        meshes_.push_back({shape, world, appearance ? appearance->GetMaterial() : Material{}});
        continue;
      }
      if (!appearance || appearance->Textures().empty()) continue;
      const auto& texture = appearance->Textures().front();
      if (!texture || texture->Dimension() != 3) continue;
      const auto& cube = static_cast<const VolumeCube&>(*shape);
      const auto& tf = appearance->GetTransferFunction() ? appearance->GetTransferFunction() : defaultTransfer_;
      VolumeItem item{&cube, world, texture.get(), tf.get()};
      const glm::vec2 range = texture->ValueRange();
      item.textureId = cache.Texture3D(texture);
      item.transferId = cache.TransferTable(tf, range);
      if (settings.preIntegration) item.preIntegratedId = cache.PreIntegratedTable(tf, range);
      if (settings.method == "raycast" && settings.emptySpaceSkipping)
        item.blockId = cache.BlockTexture(texture, tf, range, settings.preIntegration);
      const glm::uvec3 size = texture->Size();
      item.sampleDistance = SampleDistanceOf(cube, size, sampling);
      item.opacityUnit = OpacityUnitOf(*tf, cube, size, ModelScale(world));
      item.step = item.sampleDistance * ModelScale(world);
      volumes_.push_back(item);
    }
  });
  if (lights_.count == 0) lights_.Add(glm::vec4(-view.direction, 0.0f), glm::vec3(1.0f), 0.2f);

  for (VolumeItem& item : volumes_)
    item.distance = glm::length(glm::vec3(item.model * glm::vec4(item.cube->GetBox().Center(), 1.0f)) - view.eye);
  std::stable_sort(volumes_.begin(), volumes_.end(),
                   [](const VolumeItem& a, const VolumeItem& b) { return a.distance > b.distance; });
}

}  // namespace aura
