#include "processors/SortLastProcessor.h"

#include <numeric>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Scene.h"
#include "aura/sdk/Frame.h"
#include "core/ClusterSession.h"
#include "core/sortlast/BrickCrop.h"

namespace aura {

void SortLastProcessor::doConfigure(ProcessorParams& params, Environment& environment) {
  session_ = environment.Cluster();
  if (!session_) params.Fail("name", "sort_last", "a slave chain: sort_last runs only in aura-slave");
  // The config parser has checked the name already.
  order_ = OrderFromName(environment.GetConfig().sortLast.order).value_or(Order::Bsp);
}

void SortLastProcessor::doProcess(Frame& frame) {
  const auto volumes = CropSceneToBrick(frame.scene, session_->Rank(), session_->WorldSize());
  if (volumes.empty()) {
    // Nothing to split (opaque meshes only): every rank renders the whole
    // scene, and the order is only a convention.
    std::vector<unsigned> ranks(session_->WorldSize());
    std::iota(ranks.begin(), ranks.end(), 0u);
    session_->SetVisibility(std::move(ranks));
    return;
  }
  // The first volume decides the order. TODO(#4): several volumes in one
  // scene need one decomposition over all of them.
  const CroppedVolume& v = volumes.front();
  session_->SetVisibility(BackToFront(v.tree, v.gridBox, v.world, *frame.scene.GetCamera(), order_));
}

}  // namespace aura
