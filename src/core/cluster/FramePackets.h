// The per-frame messages (docs/protocol.md): SceneUpdate carries the scene
// delta and the master's input events of a frame; DisplayInput and
// FrameInput carry input from the display and its latency bookkeeping; FrameDone flows back up
// the forwarding tree once a frame is done; DisplayTiles carries a rank's
// part of the final image to the display server.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "aura/Config.h"
#include "aura/Event.h"
#include "aura/Image.h"
#include "core/compositing/LinkModel.h"
#include "core/compositing/Tile.h"
#include "core/net/Message.h"

namespace aura {

// The frame size is the master's, a property of the session: every slave
// renders at it (aura-slave reads it from the first update, FrameSizeOf).
struct FrameSize {
  std::uint32_t width = 0, height = 0;
  friend bool operator==(const FrameSize&, const FrameSize&) = default;
};

struct FrameUpdate {
  bool verify = false;  // slaves report their replica's SceneHash in FrameDone
  FrameSize size;       // the master's Display width x height
  std::vector<InputEvent> events;
  std::vector<std::byte> scene;  // SceneEncoder records
};

// One entry per slave of the sender's forwarding subtree.
struct ReplicaReport {
  std::uint32_t rank = 0;
  std::uint64_t sceneHash = 0;  // 0 unless the frame asked to verify
};

net::Message PackFrameUpdate(const FrameUpdate& update, std::uint64_t frame);
FrameUpdate UnpackFrameUpdate(const net::Message& message);  // DecodeError
FrameSize FrameSizeOf(const net::Message& message);          // of a SceneUpdate, without the scene; DecodeError
net::Message PackFrameDone(const std::vector<ReplicaReport>& reports, std::uint64_t frame);
std::vector<ReplicaReport> UnpackFrameDone(const net::Message& message);  // DecodeError

// What one rank sends to the display for one frame: the payload of its one
// DisplayTiles message.
struct DisplayPiece {
  std::uint32_t rank = 0;
  std::uint32_t worldSize = 0;
  std::uint32_t width = 0, height = 0;  // of the final image
  Image::Format format = Image::Format::RGBA8;
  std::vector<Tile> tiles;  // may be empty (binary swap's extra ranks)
};

// u32 rank, u32 worldSize, u32 width, u32 height, u8 format (0 RGBA8,
// 1 RGBA32F), u32 tileCount, then the tiles (WriteTile); the frame is in
// the header. With Compress::Lz4 a DisplayTilesLz4 message: that payload as
// an LZ4 block (core/base/Lz4.h).
// Compress::Auto sends dense here; PackDisplayTilesAuto decides.
net::Message PackDisplayTiles(const DisplayPiece& piece, std::uint64_t frame, Compress compress = Compress::Off);
// compress="auto" on the display link: dense, or DisplayTilesLz4 where
// `links` finds that LZ4 pays at the link's `rate` (LinkModel::kDisplayLink;
// the same bytes as PackDisplayTiles with Compress::Lz4).
net::Message PackDisplayTilesAuto(const DisplayPiece& piece, std::uint64_t frame, LinkModel& links,
                                  std::optional<double> rate);
std::size_t DisplayTilesBytes(const DisplayPiece& piece);  // the dense payload's size
// Either type; an LZ4 payload decompresses to at most `maxBytes` (the
// display's maxMessageBytes, the bound of an uncompressed one). DecodeError
// "DisplayTiles message: <field>: <what>" if malformed.
DisplayPiece UnpackDisplayTiles(const net::Message& message, std::size_t maxBytes = std::size_t(512) << 20);

// Input taken at the display (its window or browser viewer), for the
// master's reactors: 1..kMaxDisplayInputEvents events, each with its time on
// the display's InputClock().
inline constexpr std::uint32_t kMaxDisplayInputEvents = 1024;
net::Message PackDisplayInput(const std::vector<InputEvent>& events);
std::vector<InputEvent> UnpackDisplayInput(const net::Message& message);  // DecodeError

// The master tells the display which of its events a frame is the first to
// apply (their times), before the frame's SceneUpdate: the display measures
// input-to-display latency on its own clock when it presents that frame.
inline constexpr std::uint32_t kMaxFrameInputTimes = 4096;
net::Message PackFrameInput(const std::vector<double>& times, std::uint64_t frame);
std::vector<double> UnpackFrameInput(const net::Message& message);  // DecodeError

// The largest final image a piece may announce (as Display width/height).
inline constexpr std::uint32_t kMaxDisplaySize = 16384;
// The most ranks a piece may announce, as aura-ars and aura-display
// --expect allow: the display sizes its per-frame rank lists by it.
inline constexpr std::uint32_t kMaxWorldSize = 4096;

}  // namespace aura
