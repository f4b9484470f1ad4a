#include "aura/Viewport.h"

#include "aura/Environment.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/Processor.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {

Viewport::Viewport(std::string type, std::vector<std::unique_ptr<Processor>> processors)
    : type_(std::move(type)), processors_(std::move(processors)) {}

Viewport::~Viewport() = default;

void Viewport::Run(Frame& frame) {
  for (auto& p : processors_) {
    if (frame.endSession) return;
    const PerfScope scope(&frame.environment.Performance(), p->Name());
    p->Process(frame);
  }
}

void Viewport::Finish() {
  for (auto& p : processors_) p->Finish();
}

}  // namespace aura
