#include "core/compositing/PixelExchange.h"

#include <string>

#include "core/base/Bytes.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/Sparse.h"
#include "core/net/Message.h"

namespace aura {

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

}  // namespace aura
