// The sort-last compositing strategies behind one interface (the table that
// lists them with their capabilities: StrategyTable.h). A strategy runs on every
// rank with that rank's partial image and ends with what the rank sends to
// the display (tiles, see Tile.h); AssembleFinalImage turns what the
// display receives into the final image. docs/compositing/ has a page per
// strategy.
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

// Who binary swap pairs with, for one frame: the k-d tree's pairing (see
// SwapPlanFromTree) or one derived from the visibility order alone
// (SwapPlanFromOrder). ValidateSwapPlan says what a plan must satisfy.
struct SwapPlan {
  struct Exchange {
    int partner = -1;
    bool partnerInFront = false;  // the partner's composite is nearer the eye in this frame
    bool keepLow = true;          // keep the low half (left of an x split, bottom of a y split)
  };
  struct Entry {
    int foldTo = -1;                // >= 0: an extra rank: sends its whole image there, then has no tile
    int foldFrom = -1;              // >= 0: composites that extra rank's whole image before the rounds
    bool foldFromInFront = false;
    std::vector<Exchange> rounds;   // bottom-up, one per round; empty for an extra rank
  };
  std::vector<Entry> ranks;  // indexed by rank
};

// Everything a strategy needs besides the image.
struct CompositeContext {
  Communicator& comm;
  std::span<const int> order;            // back to front: order[0] farthest; a permutation of 0..Size()-1
  const SwapPlan* swapPlan = nullptr;    // binary swap; null: SwapPlanFromOrder(order)
  const Compositor* compositor = nullptr;  // null: the premultiplied CpuCompositor
  std::span<const float> depth{};        // this rank's window depths, rows as the image's (needsDepth)
  Sparse sparse = Sparse::Off;           // the form of every pixel message between ranks (SortLast sparse)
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

// Helpers for the strategy files.
// The message from `from` with `tag`, which must hold `region`'s pixels in
// `format`: NetError "rank 0: rank 2 sent 100 bytes for region 8x8+0+0
// (RGBA8), expected 256" otherwise.
std::vector<std::byte> ReceiveRegion(Communicator& comm, int from, std::uint32_t tag, const Region& region,
                                     Image::Format format);
// The position of `rank` in `order` (a checked permutation).
int PositionOf(std::span<const int> order, int rank);

// One rank's pixel messages in a frame, in the form ctx.sparse names. Off:
// packed rows (PackRegion), blended with Compositor::Over after
// ReceiveRegion's size check. Rect and Rle: EncodeRegion's form, blended on
// it (Compositor::OverEncoded). Those also keep the bounding rectangle of
// the image's pixels with alpha != 0 inside the region last received into
// (ActiveBounds once per new region, grown by what arrives), so that a piece
// arriving where the image is still transparent is pasted (PasteEncoded)
// instead of blended: the same pixels, bit for bit when premultiplied.
class PixelExchange {
 public:
  PixelExchange(Image& image, const CompositeContext& ctx, const Compositor& compositor);
  void Send(int rank, std::uint32_t tag, const Region& region);
  // Composites `region`'s pixels from `rank` on `side`. NetError naming the
  // rank if they have the wrong size (Off) or are malformed (Rect, Rle):
  // "rank 0: rank 2 sent a bad sparse region 8x8+0+0 (RGBA8): mode 7 (...)".
  void Receive(int rank, std::uint32_t tag, const Region& region, Side side);

 private:
  Image& image_;
  Communicator& comm_;
  const Compositor& compositor_;
  Sparse sparse_;
  Region known_;   // the region whose active pixels `active_` bounds
  Region active_;  // holds every pixel of image_ inside known_ with alpha != 0
};

// --- binary swap plans ---------------------------------------------------

// For the k-d tree of Decompose() (sortlast/Decomposition.h): the binary
// tree over ranks 0..n-1 in index order (rank r is leaf r) whose node
// holding ranks [lo, hi) has the children [lo, s) and [s, hi),
// s = lo + (hi - lo) / 2 (the left side takes ranks/2). With p the largest
// power of two <= n, its leaves lie at depth log2(p) or one deeper, and the
// deeper ones are sibling pairs (r, r+1): r+1 folds into r. The p remaining
// ranks swap bottom-up with the partners the tree gives, the same every
// frame; only partnerInFront follows `order`. UsageError (from
// ValidateSwapPlan) if `order` is not a back-to-front traversal of the tree
// (the bsp order is; the centroid order may not be: use SwapPlanFromOrder).
SwapPlan SwapPlanFromTree(std::span<const int> order);
// From the order alone, right for any order (e.g. sorted by centroid):
// positions 2i+1 fold into 2i for the first n - p pairs, then the survivors
// swap with neighbours in the order. Partners change with the viewpoint.
SwapPlan SwapPlanFromOrder(std::span<const int> order);
// Checks that a plan composites every pixel of every rank exactly once and
// in order: extra ranks fold into a survivor adjacent in the order; all
// survivors (a power of two) have the same number of rounds; partners are
// mutual, hold the same region and adjacent ranges of the order, disagree on
// keepLow and partnerInFront and say truly who is in front. UsageError
// naming the first violation.
void ValidateSwapPlan(const SwapPlan& plan, std::span<const int> order);

// The regions of one rank's rounds, as the strategy runs them. Round j
// splits the current region on x if j is even, on y if odd (the other axis
// if that side is under 2 pixels); the low half is the first floor(size/2).
struct SwapRound {
  Region keep;
  Region send;
};
struct SwapSchedule {
  std::vector<SwapRound> rounds;
  Region tile;        // the final region (empty for an extra rank)
  bool extra = false;  // folds into another rank and has no tile
};
SwapSchedule BinarySwapSchedule(const SwapPlan& plan, int rank, unsigned width, unsigned height);

}  // namespace aura
