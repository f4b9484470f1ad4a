// Slave chain, before opengl: crops the replica to this rank's brick and
// orders the bricks by visibility from the current viewpoint.
#pragma once

#include "aura/sdk/Processor.h"
#include "core/scene/Sampling.h"
#include "core/sortlast/BrickCrop.h"
#include "core/sortlast/VisibilityOrder.h"

namespace aura {

class ClusterSession;

// Every frame (cheap when nothing changed): CropSceneToBrick(scene, rank,
// world size) cuts each volume down to the k-d brick of this rank, once per
// texture revision and, with <SortLast balance="voxels">, again when a
// transfer function change moves the balanced cuts; then the visibility order of all bricks from this
// frame's camera (<SortLast order>: bsp, exact, or the thesis' centroid) goes
// to the ClusterSession for send_buffer. Every slave computes the same
// order locally, with no messages. In a mode that composites by depth
// (stencil) it instead deals the mesh geometries out to the ranks
// (AssignMeshesToRank) and throws RenderError for a volume in the scene.
// docs/processors/sort_last.md.
class SortLastProcessor : public Processor {
 private:
  void doConfigure(ProcessorParams& params, Environment& environment) override;
  void doProcess(Frame& frame) override;

  ClusterSession* session_ = nullptr;
  Order order_ = Order::Bsp;
  Balance balance_ = Balance::Off;  // <SortLast balance>
  bool byDepth_ = false;  // the SortLast mode's strategy needs depth
  SamplingSettings sampling_;  // <Renderer sampling, slices>: the bricks' ghost voxels and sample distance
};

}  // namespace aura
