#include "processors/SortLastProcessor.h"

#include <numeric>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Scene.h"
#include "aura/sdk/Frame.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "core/cluster/ClusterSession.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/sortlast/MeshAssignment.h"

namespace aura {

void SortLastProcessor::doConfigure(ProcessorParams& params, Environment& environment) {
  session_ = environment.Cluster();
  if (!session_) params.Fail("name", "sort_last", "a slave chain: sort_last runs only in aura-slave");
  // The config parser has checked the name already.
  order_ = OrderFromName(environment.GetConfig().sortLast.order).value_or(Order::Bsp);
  const std::string& balance = environment.GetConfig().sortLast.balance;
  balance_ = balance == "off" ? Balance::Off : balance == "blocks" ? Balance::Blocks : Balance::Voxels;
  const StrategyInfo* strategy = FindStrategy(environment.GetConfig().sortLast.mode);
  byDepth_ = strategy && strategy->needsDepth;
  const Config::Renderer& renderer = environment.GetConfig().renderer;
  sampling_ = SamplingSettings{renderer.sampling, renderer.slices};
}

void SortLastProcessor::doProcess(Frame& frame) {
  std::vector<unsigned> ranks(session_->WorldSize());
  std::iota(ranks.begin(), ranks.end(), 0u);
  if (byDepth_) {
    // Stencil mode: the display keeps the nearest surface per pixel, which
    // is right for opaque surfaces only; a volume's slices blend and write
    // no depth. The order is only a convention.
    Traverse(frame.scene, [](Node& node, const glm::mat4&) {
      if (node.Type() != NodeType::Geometry) return;
      const auto& g = static_cast<const Geometry&>(node);
      for (const auto& shape : g.Shapes())
        if (shape && shape->GetKind() == Shape::Kind::VolumeCube)
          throw RenderError("sort_last: SortLast mode \"stencil\" composites opaque meshes by depth; geometry '" +
                            g.Name() + "' (id " + std::to_string(g.Id()) +
                            ") is a volume, which needs a blending mode (normal, binaryswap, directsend, pipeline)");
    });
    AssignMeshesToRank(frame.scene, session_->Rank(), session_->WorldSize());
    session_->SetVisibility(std::move(ranks));
    return;
  }
  const auto volumes = CropSceneToBrick(frame.scene, session_->Rank(), session_->WorldSize(), sampling_, balance_);
  if (volumes.empty()) {
    // Nothing to split (opaque meshes only): every rank renders the whole
    // scene, and the order is only a convention.
    session_->SetVisibility(std::move(ranks));
    return;
  }
  // The first volume decides the order. TODO(#4): several volumes in one
  // scene need one decomposition over all of them.
  const CroppedVolume& v = volumes.front();
  session_->SetVisibility(BackToFront(v.tree, v.gridBox, v.world, *frame.scene.GetCamera(), order_));
}

}  // namespace aura
