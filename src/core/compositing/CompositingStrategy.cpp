#include "core/compositing/CompositingStrategy.h"

#include "aura/Error.h"
#include "core/base/Bytes.h"
#include "core/compositing/CpuCompositor.h"
#include "core/compositing/Sparse.h"
#include "core/net/Message.h"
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

std::vector<std::byte> ReceiveRegion(Communicator& comm, int from, std::uint32_t tag, const Region& region,
                                     Image::Format format) {
  std::vector<std::byte> bytes = comm.Receive(from, tag);
  const std::size_t expected = RegionBytes(region, format);
  if (bytes.size() != expected)
    throw net::NetError("rank " + std::to_string(comm.Rank()) + ": rank " + std::to_string(from) + " sent " +
                        std::to_string(bytes.size()) + " bytes for region " + region.ToString() + " (" +
                        FormatName(format) + "), expected " +
                        std::to_string(expected));
  return bytes;
}

PixelExchange::PixelExchange(Image& image, const CompositeContext& ctx, const Compositor& compositor)
    : image_(image), comm_(ctx.comm), compositor_(compositor), sparse_(ctx.sparse) {}

void PixelExchange::Send(int rank, std::uint32_t tag, const Region& region) {
  comm_.Send(rank, tag,
             sparse_ == Sparse::Off ? PackRegion(image_, region, kSendSpare)
                                    : EncodeRegion(image_, region, sparse_, kSendSpare));
}

void PixelExchange::Receive(int rank, std::uint32_t tag, const Region& region, Side side) {
  if (sparse_ == Sparse::Off) {
    compositor_.Over(image_, region, ReceiveRegion(comm_, rank, tag, region, image_.GetFormat()), side);
    return;
  }
  const std::vector<std::byte> bytes = comm_.Receive(rank, tag);
  // The strategies receive into nested regions or into each region once, so
  // this scans each pixel at most once per frame.
  if (known_.Empty() || !Contains(known_, region)) {
    known_ = region;
    active_ = ActiveBounds(image_, region);
  }
  try {
    const Region arrived = Overlaps(active_, region) ? compositor_.OverEncoded(image_, region, bytes, side)
                                                     : PasteEncoded(bytes, region, image_);
    active_ = BoundingUnion(active_, arrived);
  } catch (const DecodeError& e) {
    throw net::NetError("rank " + std::to_string(comm_.Rank()) + ": rank " + std::to_string(rank) + " sent a bad " +
                        e.what());
  }
}

int PositionOf(std::span<const int> order, int rank) {
  for (std::size_t q = 0; q < order.size(); ++q)
    if (order[q] == rank) return int(q);
  AURA_ASSERT(false, "aura::PositionOf(): rank " + std::to_string(rank) + " is not in the order");
  return -1;
}

std::unique_ptr<CompositingStrategy> CreateStrategy(std::string_view name) {
  const StrategyInfo* s = FindStrategy(name);
  AURA_ASSERT(s, "aura::CreateStrategy(): unknown compositing strategy \"" + std::string(name) + "\" (known: " +
                     StrategyNames() + ")");
  return s->create();
}

}  // namespace aura
