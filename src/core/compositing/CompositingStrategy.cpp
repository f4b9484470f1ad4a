#include "core/compositing/CompositingStrategy.h"

#include "aura/Error.h"
#include "core/compositing/CpuCompositor.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {
namespace {

void checkOrder(std::span<const int> order, int size) {
  const std::string where = "aura::CompositingStrategy::Composite(): ";
  AURA_ASSERT(int(order.size()) == size, where + "the order has " + std::to_string(order.size()) +
                                             " ranks, the world " + std::to_string(size));
  std::vector<bool> seen(std::size_t(size), false);
  for (const int r : order) {
    AURA_ASSERT(r >= 0 && r < size, where + "the order names rank " + std::to_string(r) + " in a world of " +
                                        std::to_string(size));
    AURA_ASSERT(!seen[std::size_t(r)], where + "the order names rank " + std::to_string(r) + " twice");
    seen[std::size_t(r)] = true;
  }
}

}  // namespace

CompositeResult CompositingStrategy::Composite(Image image, const CompositeContext& ctx) const {
  checkOrder(ctx.order, ctx.comm.Size());
  // Its self time is the strategy's own work: packing, bookkeeping.
  const PerfScope scope(ctx.comm.Monitor(), "composite");
  static const CpuCompositor premultiplied;
  return doComposite(image, ctx, ctx.compositor ? *ctx.compositor : premultiplied);
}

int PositionOf(std::span<const int> order, int rank) {
  for (std::size_t q = 0; q < order.size(); ++q)
    if (order[q] == rank) return int(q);
  AURA_ASSERT(false, "aura::PositionOf(): rank " + std::to_string(rank) + " is not in the order");
  return -1;
}

Region SentRegion(const Image& image, const Region& region, const CompositeContext& ctx) {
  return ctx.sparse == Sparse::Off ? region : ActiveBounds(image, region);
}

std::unique_ptr<CompositingStrategy> CreateStrategy(std::string_view name) {
  const StrategyInfo* s = FindStrategy(name);
  AURA_ASSERT(s, "aura::CreateStrategy(): unknown compositing strategy \"" + std::string(name) + "\" (known: " +
                     StrategyNames() + ")");
  return s->create();
}

}  // namespace aura
