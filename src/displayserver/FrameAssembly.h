// The display server's per-frame state (thesis 4.1.7): the first piece of a
// frame starts it, the pieces accumulate by rank, and once every rank has
// delivered the frame is assembled into the final image. Pure: no sockets,
// no clock of its own, so the tests drive it piece by piece.
// docs/displayserver.md.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "aura/Image.h"
#include "aura/Math.h"
#include "core/compositing/CpuCompositor.h"
#include "core/compositing/Tile.h"
#include "core/cluster/FramePackets.h"
#include "core/net/Message.h"
#include "displayserver/StencilCompositor.h"

namespace aura {

class FrameAssembly {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    std::chrono::milliseconds timeout{5000};  // since a frame's first piece
    std::size_t maxInFlight = 8;              // incomplete frames kept at once
    std::uint32_t expectWorldSize = 0;        // 0: whatever the first piece says
    AlphaMode alpha = AlphaMode::Premultiplied;
    Color background{0.0f};  // composited behind the assembled image, as stored
    const Compositor* compositor = nullptr;  // blends layered tiles; null: a CpuCompositor of `alpha`
    // Resolves frames whose pieces carry depth (stencil mode); null: the
    // CpuDepthCompositor.
    const DepthCompositor* depthCompositor = nullptr;
  };

  // A frame given up: past the timeout, or evicted as the oldest when a new
  // frame would exceed maxInFlight.
  struct Dropped {
    std::uint64_t frame = 0;
    std::chrono::milliseconds age{0};     // since its first piece
    std::vector<std::uint32_t> missing;   // ascending
    // "frame 12 incomplete after 5000 ms: missing ranks 2, 3"
    std::string Describe() const;
  };

  enum class Status {
    Pending,   // stored; the frame waits for more ranks
    Complete,  // this piece completed the frame: `image` holds it
    Late,      // the frame was dropped already; the piece is ignored
  };
  struct Result {
    Status status = Status::Pending;
    Image image;
  };

  explicit FrameAssembly(Options options);

  // Adds rank piece.rank's piece of `frame`. Throws DecodeError, leaving the
  // state as it was, if the rank is outside the world, sent this frame
  // already, disagrees with the frame's first piece on world size, size,
  // format or depth, or sends a tile that does not fit (docs/displayserver.md
  // has the exact texts). A piece with depth holds exactly one tile, of the
  // whole image, with a depth per pixel; a frame of such pieces is resolved
  // by depth (DepthCompositor), the others by AssembleFinalImage.
  Result Add(std::uint64_t frame, DisplayPiece piece, Clock::time_point now);

  // The frames evicted since the last call and those whose first piece is
  // at least `timeout` old at `now`, oldest first; they are forgotten.
  std::vector<Dropped> Expire(Clock::time_point now);

  std::size_t InFlight() const { return frames_.size(); }
  // The ranks of a world of `worldSize` that have not delivered `frame` yet
  // (all of them if it has not started), ascending.
  std::vector<std::uint32_t> Missing(std::uint64_t frame, std::uint32_t worldSize) const;

 private:
  struct Pending {
    Clock::time_point started;
    std::uint32_t worldSize = 0, width = 0, height = 0;
    Image::Format format = Image::Format::RGBA8;
    bool depth = false;  // the pieces carry depth
    std::map<std::uint32_t, std::vector<Tile>> byRank;
  };

  void check(std::uint64_t frame, const DisplayPiece& piece, const Pending* existing) const;
  Image assemble(Pending& pending);
  Dropped drop(std::uint64_t frame, const Pending& pending, Clock::time_point now) const;
  void remember(std::uint64_t frame, bool completed);

  Options options_;
  CpuCompositor cpuCompositor_;
  CpuDepthCompositor cpuDepthCompositor_;
  std::map<std::uint64_t, Pending> frames_;
  std::vector<Dropped> evicted_;
  // Recently finished frames (true: completed, false: dropped), so a late
  // or repeated piece does not start the frame again.
  std::map<std::uint64_t, bool> finished_;
};

}  // namespace aura
