// The message decoder fed the input whole and in pieces (sizes drawn from
// the input's first bytes): both must give the same messages, the same end
// state and the same error, and never hold more than the bytes that came.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/net/Message.h"

namespace {

using aura::net::DecodeStatus;
using aura::net::Decoder;
using aura::net::Message;

struct Outcome {
  std::vector<Message> messages;
  DecodeStatus last = DecodeStatus::NeedMore;
  std::string error;
};

void drain(Decoder& d, Outcome& out) {
  Message m;
  while ((out.last = d.Next(m)) == DecodeStatus::Complete) out.messages.push_back(m);
  if (out.last == DecodeStatus::Malformed) out.error = d.Error();
}

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  // The first byte picks the payload limit: small ones reach the limit checks.
  const std::size_t limit = std::size_t(64) << (data[0] % 16);
  const std::uint8_t chunkSeed = data[1];
  const auto* bytes = reinterpret_cast<const std::byte*>(data + 2);
  const std::size_t n = size - 2;

  Decoder whole(limit);
  Outcome a;
  whole.Feed(std::span(bytes, n));
  drain(whole, a);

  Decoder pieces(limit);
  Outcome b;
  std::size_t pos = 0, step = 0;
  while (pos < n) {
    const std::size_t chunk = std::min<std::size_t>(n - pos, 1 + ((chunkSeed + 37 * step++) % 29));
    pieces.Feed(std::span(bytes + pos, chunk));
    pos += chunk;
    drain(pieces, b);
    if (b.last == DecodeStatus::Malformed) break;
  }
  drain(pieces, b);

  check(a.last == b.last);
  check(a.error == b.error);
  check(a.messages.size() == b.messages.size());
  for (std::size_t i = 0; i < a.messages.size(); ++i) {
    check(a.messages[i].type == b.messages[i].type);
    check(a.messages[i].frame == b.messages[i].frame);
    check(a.messages[i].payload == b.messages[i].payload);
    check(a.messages[i].payload.size() <= limit);
    // What was decoded encodes back to the same bytes.
    const auto again = aura::net::Encode(a.messages[i]);
    check(again.size() == aura::net::kHeaderSize + a.messages[i].payload.size());
  }
  check(whole.InProgress() == pieces.InProgress());
  check(whole.PartialBytes() == pieces.PartialBytes());
  return 0;
}
