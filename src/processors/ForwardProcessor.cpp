#include "processors/ForwardProcessor.h"

#include "aura/Environment.h"
#include "core/cluster/ClusterSession.h"

namespace aura {

void ForwardProcessor::doConfigure(ProcessorParams& params, Environment& environment) {
  session_ = environment.Cluster();
  if (!session_) params.Fail("name", "forward", "a slave chain: forward runs only in aura-slave");
}

void ForwardProcessor::doProcess(Frame&) { session_->ForwardCurrent(); }

void ForwardProcessor::doFinish() { session_->SayGoodbye(); }

}  // namespace aura
