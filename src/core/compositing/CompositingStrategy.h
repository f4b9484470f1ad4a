// The sort-last compositing strategies behind one interface (the table that
// lists them with their capabilities: StrategyTable.h). A strategy runs on
// every rank with that rank's partial image and ends with what the rank
// sends to the display (tiles, see Tile.h); AssembleFinalImage turns what
// the display receives into the final image. docs/compositing/ has a page
// per strategy.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/compositing/Compositor.h"
#include "core/compositing/Communicator.h"
#include "core/compositing/Region.h"
#include "core/compositing/StrategyTable.h"
#include "core/compositing/Tile.h"

namespace aura {

struct SwapPlan;  // SwapPlan.h
class LinkModel;  // LinkModel.h

// Everything a strategy needs besides the image.
struct CompositeContext {
  Communicator& comm;
  std::span<const int> order;            // back to front: order[0] farthest; a permutation of 0..Size()-1
  const SwapPlan* swapPlan = nullptr;    // binary swap; null: SwapPlanFromOrder(order)
  const Compositor* compositor = nullptr;  // null: the premultiplied CpuCompositor
  std::span<const float> depth{};        // this rank's window depths, rows as the image's (needsDepth)
  Sparse sparse = Sparse::Off;           // the form of every pixel message between ranks (SortLast sparse)
  Compress compress = Compress::Off;     // LZ4 on top of it (SortLast compress)
  LinkModel* links = nullptr;            // compress Auto: decides per message; kept across frames
};

// What one rank sends to the display (possibly nothing).
struct CompositeResult {
  std::vector<Tile> tiles;
};

class CompositingStrategy {
 public:
  virtual ~CompositingStrategy() = default;
  // Runs this rank's part; every rank of ctx.comm must call it in the same
  // frame with the same order and plan and images of one size and format.
  // `image` is this rank's partial image (consumed: it is the working
  // buffer). UsageError for a bad order or plan; NetError if a peer fails,
  // times out or sends pixels of the wrong size (naming the rank).
  CompositeResult Composite(Image image, const CompositeContext& ctx) const;

 private:
  virtual CompositeResult doComposite(Image& image, const CompositeContext& ctx, const Compositor& compositor) const = 0;
};

// UsageError "aura::CreateStrategy(): unknown compositing strategy "x"
// (known: ...)" for a name not in the table.
std::unique_ptr<CompositingStrategy> CreateStrategy(std::string_view name);

// The factories the table points to, one per strategy file.
std::unique_ptr<CompositingStrategy> MakeNormalStrategy();
std::unique_ptr<CompositingStrategy> MakeBinarySwapStrategy();
std::unique_ptr<CompositingStrategy> MakeDirectSendStrategy();
std::unique_ptr<CompositingStrategy> MakePipelineStrategy();
std::unique_ptr<CompositingStrategy> MakeStencilStrategy();

// For the strategy files: the position of `rank` in `order` (a checked
// permutation).
int PositionOf(std::span<const int> order, int rank);

// For the strategy files: the part of `region` a rank sends to the display.
// Off: all of it. With a sparse setting, the bounding rectangle of its pixels
// with alpha != 0 (empty if there are none): the tile format carries any
// region, and the display's image is transparent where no tile lands.
Region SentRegion(const Image& image, const Region& region, const CompositeContext& ctx);

}  // namespace aura
