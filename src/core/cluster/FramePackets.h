// The per-frame messages between master and slaves (docs/protocol.md):
// SceneUpdate carries the scene delta and the master's input events of a
// frame; FrameDone flows back up the forwarding tree once a frame is done.
#pragma once

#include <cstdint>
#include <vector>

#include "aura/Event.h"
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

}  // namespace aura
