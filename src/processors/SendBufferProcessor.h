// Slave chain, after opengl: reads the framebuffer back and composites it
// with the other ranks' (<SortLast mode>), sending the result to the display.
#pragma once

#include <memory>

#include "aura/sdk/Processor.h"

namespace aura {

class ClusterSession;
namespace net {
class Connection;
}

// Reads the render target back (glReadPixels: RGBA8 or float) and, in
// `normal` mode (thesis 4.3.1), sends the whole buffer with this rank's
// position in the visibility order to the display server (Server display),
// which composites all ranks back to front. One DisplayTiles message per
// rank and frame. docs/processors/send_buffer.md.
class SendBufferProcessor : public Processor {
 public:
  SendBufferProcessor();
  ~SendBufferProcessor() override;

 private:
  void doConfigure(ProcessorParams& params, Environment& environment) override;
  void doProcess(Frame& frame) override;
  void doFinish() override;

  ClusterSession* session_ = nullptr;
  std::unique_ptr<net::Connection> display_;
};

}  // namespace aura
