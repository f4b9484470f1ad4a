// The display's frame assembly fed hostile DisplayTiles messages: the first
// byte sets the options (expected world size, frames in flight, alpha),
// then each step is u8 op, u8 frame, u16 length and that many payload bytes
// (op bit 0: an LZ4 message; bits 1-3: milliseconds the clock moves on;
// bit 4: Expire() before the piece). Every piece is a DecodeError or
// accepted; a refused one leaves the assembly as it was; a completed frame
// has the size its pieces said; frames in flight stay within the bound; a
// dropped frame names the ranks it missed, ascending.
#include <cstdint>
#include <cstdlib>

#include "aura/Error.h"
#include "core/cluster/FramePackets.h"
#include "displayserver/FrameAssembly.h"

namespace {

using namespace aura;

void check(bool ok) {
  if (!ok) std::abort();
}

void checkDropped(const std::vector<FrameAssembly::Dropped>& dropped) {
  for (const auto& d : dropped) {
    check(!d.missing.empty());
    for (std::size_t i = 1; i < d.missing.size(); ++i) check(d.missing[i - 1] < d.missing[i]);
    check(d.Describe().starts_with("frame " + std::to_string(d.frame) + " incomplete after "));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  FrameAssembly::Options options;
  options.timeout = std::chrono::milliseconds(50);
  options.expectWorldSize = data[0] % 4;
  options.maxInFlight = 1 + (data[0] >> 2) % 4;
  options.alpha = data[0] & 0x40 ? AlphaMode::Straight : AlphaMode::Premultiplied;
  FrameAssembly assembly(options);
  auto now = FrameAssembly::Clock::time_point{};
  for (std::size_t pos = 1; pos + 4 <= size;) {
    const std::uint8_t op = data[pos];
    const std::uint64_t frame = data[pos + 1];
    const std::size_t n = std::min<std::size_t>(data[pos + 2] | std::size_t(data[pos + 3]) << 8, size - pos - 4);
    const auto* payload = reinterpret_cast<const std::byte*>(data + pos + 4);
    pos += 4 + n;
    now += std::chrono::milliseconds((op >> 1) & 7);
    if (op & 0x10) checkDropped(assembly.Expire(now));
    const net::Message message{op & 1 ? net::MessageType::DisplayTilesLz4 : net::MessageType::DisplayTiles, frame,
                               std::vector<std::byte>(payload, payload + n)};
    DisplayPiece piece;
    try {
      piece = UnpackDisplayTiles(message, std::size_t(1) << 20);
    } catch (const DecodeError&) {
      continue;
    }
    const std::uint32_t world = std::min<std::uint32_t>(piece.worldSize, 64);
    const std::size_t inFlight = assembly.InFlight();
    const auto missing = assembly.Missing(frame, world);
    const auto [width, height] = std::pair(piece.width, piece.height);
    try {
      const auto result = assembly.Add(frame, std::move(piece), now);
      if (result.status == FrameAssembly::Status::Complete) {
        check(result.image.Width() == width && result.image.Height() == height);
        check(assembly.Missing(frame, world).size() == world);
      }
    } catch (const DecodeError&) {
      check(assembly.InFlight() == inFlight);
      check(assembly.Missing(frame, world) == missing);
    }
    check(assembly.InFlight() <= options.maxInFlight);
  }
  checkDropped(assembly.Expire(now + std::chrono::hours(1)));
  check(assembly.InFlight() == 0);
  return 0;
}
