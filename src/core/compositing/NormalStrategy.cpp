// Normal mode (thesis 4.3.1): no compositing among the ranks. Each rank's
// whole image goes to the display as a layer at its position in the order;
// the display composites the n layers back to front (AssembleFinalImage).
// With a sparse setting the layer shrinks to SentRegion: what it leaves out
// is transparent, which `over` leaves unchanged.
#include "core/compositing/CompositingStrategy.h"

namespace aura {
namespace {

class NormalStrategy final : public CompositingStrategy {
  CompositeResult doComposite(Image& image, const CompositeContext& ctx, const Compositor&) const override {
    CompositeResult result;
    const Region whole = FullRegion(image);
    const Region layer = SentRegion(image, whole, ctx);
    const int position = PositionOf(ctx.order, ctx.comm.Rank());
    if (layer == whole)
      result.tiles.push_back(Tile{whole, std::move(image), position});
    else if (!layer.Empty())
      result.tiles.push_back(Tile{layer, CopyRegion(image, layer), position});
    return result;
  }
};

}  // namespace

std::unique_ptr<CompositingStrategy> MakeNormalStrategy() { return std::make_unique<NormalStrategy>(); }

}  // namespace aura
