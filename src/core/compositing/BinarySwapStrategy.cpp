// Binary swap (Ma et al., "Parallel volume rendering using binary-swap
// compositing", 1994; thesis 4.3.4), with the folding of IceT's bswap for
// rank counts that are not powers of two.
//
// With p the largest power of two <= n, the n - p extra ranks first send
// their whole image to a partner next to them in the visibility order,
// which composites it on the right side, and then drop out. The p survivors
// run log2(p) rounds: each splits its current region in two, keeps one half,
// sends the other to its partner and composites the partner's half of the
// kept one, in front or behind. Partners always hold adjacent runs of the
// order (ValidateSwapPlan checks it), so every `over` is in order, and after
// the last round each survivor holds one tile of the final image. A survivor
// sends xy/2 + xy/4 + ... + xy/p = xy(1 - 1/p) pixels.
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/PixelExchange.h"
#include "core/compositing/SwapPlan.h"

namespace aura {
namespace {

constexpr std::uint32_t kFoldTag = 0;
constexpr std::uint32_t kRoundTag = 1;  // + round

class BinarySwapStrategy final : public CompositingStrategy {
  CompositeResult doComposite(Image& image, const CompositeContext& ctx, const Compositor& compositor) const override {
    Communicator& comm = ctx.comm;
    const int me = comm.Rank();
    SwapPlan derived;
    if (!ctx.swapPlan) derived = SwapPlanFromOrder(ctx.order);
    const SwapPlan& plan = ctx.swapPlan ? *ctx.swapPlan : derived;
    ValidateSwapPlan(plan, ctx.order);

    const SwapPlan::Entry& entry = plan.ranks[std::size_t(me)];
    const Region whole = FullRegion(image);
    PixelExchange exchange(image, ctx, compositor);
    CompositeResult result;
    if (entry.foldTo >= 0) {
      exchange.Send(entry.foldTo, kFoldTag, whole);
      return result;
    }
    if (entry.foldFrom >= 0)
      exchange.Receive(entry.foldFrom, kFoldTag, whole, entry.foldFromInFront ? Side::Front : Side::Behind);

    const SwapSchedule schedule = BinarySwapSchedule(plan, me, image.Width(), image.Height());
    for (std::size_t j = 0; j < schedule.rounds.size(); ++j) {
      const SwapPlan::Exchange& x = entry.rounds[j];
      const SwapRound& round = schedule.rounds[j];
      const auto tag = kRoundTag + std::uint32_t(j);
      exchange.Send(x.partner, tag, round.send);
      exchange.Receive(x.partner, tag, round.keep, x.partnerInFront ? Side::Front : Side::Behind);
    }
    const Region sent = SentRegion(image, schedule.tile, ctx);
    if (!sent.Empty()) result.tiles.push_back(Tile{sent, CopyRegion(image, sent)});
    return result;
  }
};

}  // namespace

std::unique_ptr<CompositingStrategy> MakeBinarySwapStrategy() { return std::make_unique<BinarySwapStrategy>(); }

}  // namespace aura
