// Slave chain, after opengl: reads the framebuffer back and composites it
// with the other ranks' (<SortLast mode>), sending the result to the display.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "aura/sdk/Processor.h"
#include "core/base/BackgroundJob.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/LinkModel.h"

namespace aura {

class ClusterSession;
namespace net {
class Connection;
}

// Reads the render target back (glReadPixels: RGBA8 or float) and runs the
// compositing strategy named by <SortLast mode> with the other ranks over
// the session's peer links, in this frame's visibility order (sort_last's).
// What the strategy leaves on this rank (tiles of the final image, or the
// whole buffer as a layer in normal mode) goes to the display server
// (Server display) as one DisplayTiles message per rank and frame, also when
// it is empty (binary swap's folded ranks), so the display knows the rank is
// alive. A mode that needs depth (stencil) also reads the depth buffer back
// for the strategy; <SortLast compose="gl"> blends with a GlCompositor in
// this slave's own context. With <SortLast overlap="on"> the compositing and
// the send run on a thread of their own (BackgroundJob) while the chain goes
// on with the next frame. docs/processors/send_buffer.md.
class SendBufferProcessor : public Processor {
 public:
  SendBufferProcessor();
  ~SendBufferProcessor() override;

 private:
  void doConfigure(ProcessorParams& params, Environment& environment) override;
  void doProcess(Frame& frame) override;
  void doFinish() override;
  // Composites this rank's image of `frame` and sends the result to the display.
  void compositeAndSend(Image image, const std::vector<int>& order, const std::vector<float>& depth,
                        std::uint64_t frame);

  ClusterSession* session_ = nullptr;
  const StrategyInfo* info_ = nullptr;
  std::unique_ptr<CompositingStrategy> strategy_;
  std::unique_ptr<Compositor> compositor_;
  Sparse sparse_ = Sparse::Off;
  Compress compress_ = Compress::Off;
  LinkModel links_;  // compress="auto": what it measured, across frames
  bool straight_ = false;  // <SortLast premultiplied="off">: composite straight colour
  bool treeOrder_ = true;  // the order is the k-d tree's (bsp): binary swap pairs by the tree
  net::Connection* display_ = nullptr;  // the session's (ClusterSession::Display)
  // overlap: the thread of compositeAndSend; last, so that it ends first.
  std::unique_ptr<BackgroundJob> worker_;
};

}  // namespace aura
