// Parallel pipeline (thesis 4.3.3), made exact for any visibility order.
//
// The ranks form a ring in visibility order: position q (rank order[q])
// sends to position q+1. The image is cut into n horizontal strips
// (StripRegion). Position q starts on strip q; at step j = 0..n-2 it sends
// its current strip, receives strip k = (q - j - 1) mod n from position q-1,
// composites it and makes k its current strip (the thesis' k = (i - j) mod n
// with steps counted from 1). After n-1 steps position q holds strip
// (q + 1) mod n, composited from all n ranks.
//
// Why this is exact: the piece arriving at position q covers a run of
// positions ending at q-1, so it lies behind q's own piece and one `over`
// adds q to the run, except where the ring wraps from the nearest position
// n-1 to the farthest, 0. A run [t, n-1] must not be composited behind 0's
// piece, since positions 1..t-1 belong between them. So the message that
// would cross the wrap (position n-1, strip t = n-1-j, for every step)
// goes instead straight to the strip's final owner, position t-1, which
// composites it in front once its own run [0, t-1] is complete; position 0
// receives nothing in the ring and starts strip t's back run with its own
// piece. Same n(n-1) messages of the same sizes as the plain ring, one
// `over` per message, and every incoming piece is composited on the side
// where it belongs.
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/PixelExchange.h"

namespace aura {
namespace {

constexpr std::uint32_t kFrontRunTag = 0;  // position n-1 -> a strip's owner
constexpr std::uint32_t kRingTag = 1;      // + step: position q -> q+1

class PipelineStrategy final : public CompositingStrategy {
  CompositeResult doComposite(Image& image, const CompositeContext& ctx, const Compositor& compositor) const override {
    Communicator& comm = ctx.comm;
    const int n = comm.Size();
    const int q = PositionOf(ctx.order, comm.Rank());
    const auto strip = [&](int k) { return StripRegion(unsigned(k), unsigned(n), image.Width(), image.Height()); };
    const auto mod = [n](int v) { return ((v % n) + n) % n; };
    PixelExchange exchange(image, ctx, compositor);

    int current = q;
    for (int j = 0; j + 1 < n; ++j) {
      const auto ringTag = kRingTag + std::uint32_t(j);
      if (q == n - 1)  // current == n-1-j: its run [current, n-1] goes to the owner, position current-1
        exchange.Send(ctx.order[current - 1], kFrontRunTag, strip(current));
      else
        exchange.Send(ctx.order[q + 1], ringTag, strip(current));
      current = mod(q - j - 1);
      if (q > 0) exchange.Receive(ctx.order[q - 1], ringTag, strip(current), Side::Behind);
    }
    if (q != n - 1)  // the front run [q+1, n-1] of strip q+1
      exchange.Receive(ctx.order[n - 1], kFrontRunTag, strip(current), Side::Front);

    CompositeResult result;
    const Region finished = strip(current);
    const Region sent = SentRegion(image, finished, ctx);
    if (!sent.Empty()) result.tiles.push_back(Tile{sent, CopyRegion(image, sent)});
    return result;
  }
};

}  // namespace

std::unique_ptr<CompositingStrategy> MakePipelineStrategy() { return std::make_unique<PipelineStrategy>(); }

}  // namespace aura
