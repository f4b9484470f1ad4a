// Stencil mode (thesis 4.2.4): 3D compositing by depth, for opaque surfaces
// split across ranks in any way. No messages among the ranks: each sends its
// whole colour and depth buffers to the display, which keeps the nearest
// surface per pixel with the two-pass stencil algorithm
// (displayserver/StencilCompositor.h). The visibility order is not used.
#include "core/compositing/CompositingStrategy.h"

#include "aura/Error.h"

namespace aura {
namespace {

class StencilStrategy final : public CompositingStrategy {
  CompositeResult doComposite(Image& image, const CompositeContext& ctx, const Compositor&) const override {
    const Region whole = FullRegion(image);
    AURA_ASSERT(ctx.depth.size() == whole.Pixels(),
                "aura::StencilStrategy: " + std::to_string(ctx.depth.size()) + " depths for a " + whole.ToString() +
                    " image (stencil mode needs the rank's depth buffer)");
    CompositeResult result;
    result.tiles.push_back(
        Tile{whole, std::move(image), Tile::kFinalLayer, std::vector<float>(ctx.depth.begin(), ctx.depth.end())});
    return result;
  }
};

}  // namespace

std::unique_ptr<CompositingStrategy> MakeStencilStrategy() { return std::make_unique<StencilStrategy>(); }

}  // namespace aura
