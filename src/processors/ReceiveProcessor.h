// Slave chain: applies the master's scene updates to the local replica.
#pragma once

#include <memory>

#include "aura/sdk/Processor.h"

namespace aura {

class ClusterSession;
class SceneReplica;

// Waits (Server timeoutMs) for the next message from upstream. A
// SceneUpdate is applied to frame.scene (the replica) and gives the frame
// its number and the master's input events; a Bye ends the session. docs/processors/receive.md.
class ReceiveProcessor : public Processor {
 public:
  ReceiveProcessor();
  ~ReceiveProcessor() override;

 private:
  void doConfigure(ProcessorParams& params, Environment& environment) override;
  void doProcess(Frame& frame) override;

  ClusterSession* session_ = nullptr;
  std::unique_ptr<SceneReplica> replica_;
};

}  // namespace aura
