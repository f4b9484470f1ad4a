#include "processors/ReceiveProcessor.h"

#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/RenderTarget.h"
#include "core/cluster/ClusterSession.h"
#include "core/cluster/SceneCodec.h"

namespace aura {

ReceiveProcessor::ReceiveProcessor() = default;
ReceiveProcessor::~ReceiveProcessor() = default;

void ReceiveProcessor::doConfigure(ProcessorParams& params, Environment& environment) {
  session_ = environment.Cluster();
  if (!session_) params.Fail("name", "receive", "a slave chain: receive runs only in aura-slave");
}

void ReceiveProcessor::doProcess(Frame& frame) {
  const net::Message& m = session_->ReceiveFromUpstream();
  if (m.type == net::MessageType::Bye) {
    frame.endSession = true;
    return;
  }
  FrameUpdate update = UnpackFrameUpdate(m);
  // aura-slave made the target at the master's size; a master whose size
  // changes mid-session (a resized window) cannot be followed.
  if (update.size != FrameSize{frame.target.Width(), frame.target.Height()})
    throw RenderError("the master's frames are " + std::to_string(update.size.width) + "x" +
                      std::to_string(update.size.height) + ", this slave renders " +
                      std::to_string(frame.target.Width()) + "x" + std::to_string(frame.target.Height()) +
                      " (the frame size is fixed for the session)");
  if (!replica_) replica_ = std::make_unique<SceneReplica>(frame.scene);
  AURA_ASSERT(&replica_->GetScene() == &frame.scene, "aura::ReceiveProcessor: the frame's scene changed");
  replica_->Apply(update.scene);
  // Hashed here, before later processors (sort-last cropping) change the replica.
  session_->SetReplicaHash(update.verify ? SceneHash(frame.scene) : 0);
  frame.number = m.frame;
  frame.events = std::move(update.events);
}

}  // namespace aura
