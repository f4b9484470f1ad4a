#include "core/sortlast/MeshAssignment.h"

#include <string>

#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"

namespace aura {

unsigned MeshOwner(std::size_t index, unsigned worldSize) {
  AURA_ASSERT(worldSize > 0, "aura::MeshOwner(): the world size is 0");
  return unsigned(index % worldSize);
}

std::vector<Geometry*> AssignMeshesToRank(Scene& scene, unsigned rank, unsigned worldSize) {
  AURA_ASSERT(rank < worldSize, "aura::AssignMeshesToRank(): rank " + std::to_string(rank) +
                                    " is not below the world size " + std::to_string(worldSize));
  std::vector<Geometry*> mine;
  std::size_t index = 0;
  Traverse(scene, [&](Node& node, const glm::mat4&) {
    if (node.Type() != NodeType::Geometry) return;
    auto& geometry = static_cast<Geometry&>(node);
    std::vector<std::shared_ptr<Shape>> shapes = geometry.Shapes();
    bool hasMesh = false;
    for (const auto& shape : shapes) hasMesh = hasMesh || (shape && shape->GetKind() == Shape::Kind::Mesh);
    if (!hasMesh) return;

    const bool owned = MeshOwner(index++, worldSize) == rank;
    bool changed = false;
    for (auto& shape : shapes) {
      if (!shape || shape->GetKind() != Shape::Kind::Mesh) continue;
      const auto* hidden = dynamic_cast<const HiddenMesh*>(shape.get());
      if (owned && hidden) {
        shape = hidden->Hidden();
        changed = true;
      } else if (!owned && !hidden) {
        shape = std::make_shared<HiddenMesh>(std::move(shape));
        changed = true;
      }
    }
    if (changed) {
      geometry.ClearShapes();
      for (auto& shape : shapes) geometry.AddShape(std::move(shape));
    }
    if (owned) mine.push_back(&geometry);
  });
  return mine;
}

}  // namespace aura
