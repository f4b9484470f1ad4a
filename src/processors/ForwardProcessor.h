// Slave chain: passes the master's messages on to this rank's children in
// the forwarding tree (Server forward: chain or tree).
#pragma once

#include "aura/sdk/Processor.h"

namespace aura {

class ClusterSession;

// Forwards the message the receive processor got, unchanged, before this
// rank renders, so the subtree works in parallel. At the end of the
// session it passes the master's Bye on. docs/processors/forward.md.
class ForwardProcessor : public Processor {
 private:
  void doConfigure(ProcessorParams& params, Environment& environment) override;
  void doProcess(Frame& frame) override;
  void doFinish() override;

  ClusterSession* session_ = nullptr;
};

}  // namespace aura
