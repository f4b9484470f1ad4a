// The end of a local chain: shows or writes the frame.
#pragma once

#include <string>

#include "aura/Math.h"
#include "aura/sdk/Processor.h"

namespace aura {

// Reads the render target's colour into frame.image (unless a processor
// before it already did), then, by <Display mode>, writes it as a PNG to the
// <Display output> pattern formatted with the frame number (headless) or
// shows it in the window (window). No parameters.
class PresentProcessor final : public Processor {
 public:
  PresentProcessor() = default;

 private:
  void doConfigure(ProcessorParams& params, Environment& environment) override;
  void doProcess(Frame& frame) override;

  bool window_ = false;
  std::string pattern_;
  Color background_{0.0f};  // <Renderer background>, under every frame
};

}  // namespace aura
