// Sort-last for opaque meshes (stencil mode): the geometries holding meshes
// are dealt out to the ranks, each rank draws only its own, and the display
// keeps the nearest surface per pixel (thesis 4.2.4).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "aura/Fwd.h"
#include "aura/Shape.h"

namespace aura {

// The rank that draws the index-th geometry holding Mesh shapes, in
// traversal order: index mod worldSize. Every rank computes it alone, with
// no messages, as sort_last does for bricks.
unsigned MeshOwner(std::size_t index, unsigned worldSize);

// What a rank puts in place of a mesh that another rank draws: an empty Mesh
// (the renderer draws nothing for it) that keeps the mesh it hides, so that
// the mesh comes back when a later assignment gives it to this rank.
class HiddenMesh final : public Mesh {
 public:
  explicit HiddenMesh(std::shared_ptr<Shape> hidden) : hidden_(std::move(hidden)) {}
  const std::shared_ptr<Shape>& Hidden() const { return hidden_; }

 private:
  std::shared_ptr<Shape> hidden_;
};

// Leaves in the scene only the meshes of the geometries this rank owns
// (MeshOwner): the Mesh shapes of every other geometry holding meshes become
// HiddenMeshes, and meshes hidden by an earlier call that this rank now owns
// are put back. Other shapes (volumes) are left alone. Safe to call every
// frame: a geometry is rebuilt only when something changes, and a geometry
// whose shapes the master's update replaced is dealt out afresh; geometries
// keep their index while they stay in the scene, hidden or not. Returns the
// geometries this rank draws, in traversal order.
std::vector<Geometry*> AssignMeshesToRank(Scene& scene, unsigned rank, unsigned worldSize);

}  // namespace aura
