#include "core/compositing/PixelExchange.h"

#include <string>

#include "aura/Error.h"
#include "core/base/Bytes.h"
#include "core/base/Lz4.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/LinkModel.h"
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
    : image_(image),
      comm_(ctx.comm),
      compositor_(compositor),
      sparse_(ctx.sparse),
      compress_(ctx.compress),
      links_(ctx.links) {
  AURA_ASSERT(compress_ != Compress::Auto || links_, "aura::PixelExchange: compress Auto without a LinkModel");
}

void PixelExchange::Send(int rank, std::uint32_t tag, const Region& region) {
  const std::size_t spare = compress_ == Compress::Lz4 ? 0 : kSendSpare;
  std::vector<std::byte> bytes = sparse_ == Sparse::Off ? PackRegion(image_, region, spare)
                                                        : EncodeRegion(image_, region, sparse_, spare);
  if (compress_ == Compress::Lz4) bytes = Lz4Compress(bytes, kSendSpare);
  if (compress_ == Compress::Auto) {
    std::byte marker = kDenseMarker;
    if (links_->ShouldCompress(rank, bytes.size(), comm_.LinkRate(rank))) {
      std::vector<std::byte> compressed = links_->Compress(rank, bytes, kSendSpare);
      // A probe that did not shrink the message sends it dense.
      if (compressed.size() < bytes.size()) {
        bytes = std::move(compressed);
        marker = kLz4Marker;
      }
    }
    bytes.push_back(marker);  // within the spare capacity
  }
  comm_.Send(rank, tag, std::move(bytes));
}

void PixelExchange::bad(int rank, const std::string& what) const {
  throw net::NetError("rank " + std::to_string(comm_.Rank()) + ": rank " + std::to_string(rank) + " sent a bad " +
                      what);
}

std::vector<std::byte> PixelExchange::receive(int rank, std::uint32_t tag, const Region& region,
                                              std::size_t maxBytes) {
  if (compress_ == Compress::Off) return comm_.Receive(rank, tag);
  std::vector<std::byte> message = comm_.Receive(rank, tag);
  if (compress_ == Compress::Auto) {
    if (message.empty()) bad(rank, "message for region " + region.ToString() + ": no compression marker");
    const std::byte marker = message.back();
    message.pop_back();
    if (marker == kDenseMarker) return message;
    if (marker != kLz4Marker)
      bad(rank, "message for region " + region.ToString() + ": compression marker " +
                    std::to_string(unsigned(marker)) + " (expected 0, dense, or 1, LZ4)");
  }
  try {
    const std::string what = "LZ4 message for region " + region.ToString();
    return links_ ? links_->Decompress(message, maxBytes, what) : Lz4Decompress(message, maxBytes, what);
  } catch (const DecodeError& e) {
    bad(rank, e.what());
  }
}

void PixelExchange::Receive(int rank, std::uint32_t tag, const Region& region, Side side) {
  const std::size_t dense = RegionBytes(region, image_.GetFormat());
  if (sparse_ == Sparse::Off) {
    if (compress_ == Compress::Off) {
      compositor_.Over(image_, region, ReceiveRegion(comm_, rank, tag, region, image_.GetFormat()), side);
      return;
    }
    const std::vector<std::byte> bytes = receive(rank, tag, region, dense);
    if (bytes.size() != dense)
      bad(rank, std::string(compress_ == Compress::Lz4 ? "LZ4 message" : "message") + " for region " +
                    region.ToString() + ": " + std::to_string(bytes.size()) + " bytes, expected " +
                    std::to_string(dense));
    compositor_.Over(image_, region, bytes, side);
    return;
  }
  const std::vector<std::byte> bytes = receive(rank, tag, region, kSparseHeaderBytes + dense);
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
    bad(rank, e.what());
  }
}

}  // namespace aura
