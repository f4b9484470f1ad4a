#include "aura/Viewport.h"

#include "aura/sdk/Frame.h"
#include "aura/sdk/Processor.h"

namespace aura {

Viewport::Viewport(std::string type, std::vector<std::unique_ptr<Processor>> processors)
    : type_(std::move(type)), processors_(std::move(processors)) {}

Viewport::~Viewport() = default;

void Viewport::Run(Frame& frame) {
  for (auto& p : processors_) {
    if (frame.endSession) return;
    p->Process(frame);
  }
}

void Viewport::Finish() {
  for (auto& p : processors_) p->Finish();
}

}  // namespace aura
