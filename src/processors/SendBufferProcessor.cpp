#include "processors/SendBufferProcessor.h"


#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/RenderTarget.h"
#include "core/cluster/ClusterSession.h"
#include "core/cluster/FramePackets.h"
#include "core/compositing/AlphaConversion.h"
#include "core/perf/PerformanceMonitor.h"
#include "core/compositing/GlCompositor.h"
#include "core/compositing/SwapPlan.h"
#include "core/net/Connection.h"

namespace aura {

SendBufferProcessor::SendBufferProcessor() = default;
SendBufferProcessor::~SendBufferProcessor() = default;

void SendBufferProcessor::doConfigure(ProcessorParams& params, Environment& environment) {
  session_ = environment.Cluster();
  if (!session_) params.Fail("name", "send_buffer", "a slave chain: send_buffer runs only in aura-slave");
  const Config& config = environment.GetConfig();
  const std::string file = config.file.empty() ? "aura.cfg" : config.file;
  info_ = FindStrategy(config.sortLast.mode);
  if (!info_)
    throw ConfigError(file, 0, "SortLast.mode", config.sortLast.mode,
                      "one of the strategies send_buffer composites with: " + StrategyNames());
  strategy_ = info_->create();
  // compose="gl": blends in this slave's own context, where opengl rendered.
  compositor_ = CreateCompositor(config, &environment.Context());
  treeOrder_ = config.sortLast.order == "bsp";
  sparse_ = config.sortLast.sparse;
  compress_ = config.sortLast.compress;
  straight_ = !config.sortLast.premultiplied;
  if (!config.server.display)
    throw ConfigError(file, 0, "Server.display", "",
                      "the host:port of aura-display, which send_buffer sends pixels to (aura-launch --display sets it)");
  display_ = &session_->Display(config, *config.server.display);
  // <Performance>: "compose" for the blending, and the display link's bytes.
  PerformanceMonitor* performance = environment.Performance().Enabled() ? &environment.Performance() : nullptr;
  compositor_->SetMonitor(performance);
  display_->SetMonitor(performance);
  if (config.sortLast.overlap) worker_ = std::make_unique<BackgroundJob>();
}

void SendBufferProcessor::doProcess(Frame& frame) {
  if (!frame.image) {
    const PerfScope scope(&frame.environment.Performance(), "readback");
    frame.image = frame.target.ReadColor();
  }
  Image image = std::move(*frame.image);
  frame.image.reset();
  std::vector<int> order(session_->Visibility().begin(), session_->Visibility().end());
  AURA_ASSERT(order.size() == session_->WorldSize(),
              "aura::SendBufferProcessor: no visibility order (put sort_last before opengl)");
  std::vector<float> depth;
  if (info_->needsDepth) {
    const PerfScope scope(&frame.environment.Performance(), "readback");
    depth = frame.target.ReadDepth();
  }
  if (!worker_) return compositeAndSend(std::move(image), order, depth, frame.number);
  // The previous frame's compositing ends first (and throws here if it failed).
  worker_->Start([this, image = std::move(image), order = std::move(order), depth = std::move(depth),
                  number = frame.number]() mutable { compositeAndSend(std::move(image), order, depth, number); });
}

void SendBufferProcessor::compositeAndSend(Image image, const std::vector<int>& order, const std::vector<float>& depth,
                                           std::uint64_t frame) {
  // The render is premultiplied; the straight `over` wants straight colour
  // (the display converts the final image back).
  if (straight_) ToStraightAlpha(image);
  DisplayPiece piece;
  piece.rank = session_->Rank();
  piece.worldSize = session_->WorldSize();
  piece.width = image.Width();
  piece.height = image.Height();
  piece.format = image.GetFormat();

  Communicator& peers = session_->Peers();
  peers.SetFrame(frame);
  SwapPlan plan;
  if (info_->usesSwapPlan) plan = treeOrder_ ? SwapPlanFromTree(order) : SwapPlanFromOrder(order);
  CompositeContext ctx{.comm = peers, .order = order};
  ctx.swapPlan = info_->usesSwapPlan ? &plan : nullptr;
  ctx.compositor = compositor_.get();
  ctx.sparse = sparse_;
  ctx.compress = compress_;
  ctx.links = &links_;
  ctx.depth = depth;
  piece.tiles = strategy_->Composite(std::move(image), ctx).tiles;
  display_->Send(compress_ == Compress::Auto
                     ? PackDisplayTilesAuto(piece, frame, links_, display_->DeliveryRate())
                     : PackDisplayTiles(piece, frame, compress_));
}

void SendBufferProcessor::doFinish() {
  if (worker_) worker_->Wait();
  display_->Close();
}

}  // namespace aura
