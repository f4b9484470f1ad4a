// Direct send (thesis 4.3.2): the final image is cut into n horizontal
// strips (StripRegion), strip k belongs to rank k. Every rank sends each
// other rank the part of its image in that rank's strip, n(n-1) messages of
// ~xy/n pixels, and composites the n pieces of its own strip in visibility
// order: its own piece is the accumulator, the farther pieces go behind it
// nearest first, the nearer ones in front of it nearest last. `over` is
// associative, so this equals the back-to-front composite.
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/PixelExchange.h"

namespace aura {
namespace {

constexpr std::uint32_t kStripTag = 1;

class DirectSendStrategy final : public CompositingStrategy {
  CompositeResult doComposite(Image& image, const CompositeContext& ctx, const Compositor& compositor) const override {
    Communicator& comm = ctx.comm;
    const int n = comm.Size();
    const int me = comm.Rank();
    const auto strip = [&](int k) { return StripRegion(unsigned(k), unsigned(n), image.Width(), image.Height()); };
    PixelExchange exchange(image, ctx, compositor);

    for (int k = 0; k < n; ++k)
      if (k != me) exchange.Send(k, kStripTag, strip(k));

    const Region mine = strip(me);
    const int position = PositionOf(ctx.order, me);
    for (int q = position - 1; q >= 0; --q) exchange.Receive(ctx.order[q], kStripTag, mine, Side::Behind);
    for (int q = position + 1; q < n; ++q) exchange.Receive(ctx.order[q], kStripTag, mine, Side::Front);

    CompositeResult result;
    const Region sent = SentRegion(image, mine, ctx);
    if (!sent.Empty()) result.tiles.push_back(Tile{sent, CopyRegion(image, sent)});
    return result;
  }
};

}  // namespace

std::unique_ptr<CompositingStrategy> MakeDirectSendStrategy() { return std::make_unique<DirectSendStrategy>(); }

}  // namespace aura
