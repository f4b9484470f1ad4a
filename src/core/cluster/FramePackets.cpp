#include "core/cluster/FramePackets.h"

namespace aura {
namespace {

constexpr std::uint32_t kMaxEvents = 1u << 16;
constexpr std::uint32_t kMaxFrameSide = 16384;  // Config's Display width and height limit

FrameSize readSize(ByteReader& r) {
  FrameSize size;
  size.width = r.Get<std::uint32_t>("width");
  size.height = r.Get<std::uint32_t>("height");
  if (size.width == 0 || size.height == 0 || size.width > kMaxFrameSide || size.height > kMaxFrameSide)
    r.Fail("frame size " + std::to_string(size.width) + "x" + std::to_string(size.height) + " outside 1.." +
           std::to_string(kMaxFrameSide));
  return size;
}

}  // namespace

net::Message PackFrameUpdate(const FrameUpdate& update, std::uint64_t frame) {
  ByteWriter w;
  w.Put<std::uint8_t>(update.verify ? 1 : 0);
  w.Put(update.size.width);
  w.Put(update.size.height);
  w.Put(std::uint32_t(update.events.size()));
  for (const InputEvent& e : update.events) {
    w.Put(e.kind);
    w.Put(std::int32_t(e.key));
    w.Put(std::int32_t(e.action));
    w.Put(std::int32_t(e.mods));
    w.Put(e.x);
    w.Put(e.y);
  }
  w.PutBytes(update.scene);
  return net::Message{net::MessageType::SceneUpdate, frame, w.Take()};
}

FrameUpdate UnpackFrameUpdate(const net::Message& message) {
  net::ExpectType(message, net::MessageType::SceneUpdate);
  ByteReader r(message.payload, "SceneUpdate message");
  FrameUpdate u;
  const auto flags = r.Get<std::uint8_t>("flags");
  if (flags > 1) r.Fail("flags: unknown bits " + std::to_string(flags));
  u.verify = flags == 1;
  u.size = readSize(r);
  const auto n = r.Get<std::uint32_t>("event count");
  if (n > kMaxEvents) r.Fail("event count " + std::to_string(n) + " exceeds " + std::to_string(kMaxEvents));
  u.events.resize(n);
  for (InputEvent& e : u.events) {
    e.kind = r.Get<InputEvent::Kind>("event kind");
    if (std::uint8_t(e.kind) > std::uint8_t(InputEvent::Kind::Close)) r.Fail("event kind: unknown");
    e.key = r.Get<std::int32_t>("event key");
    e.action = r.Get<std::int32_t>("event action");
    e.mods = r.Get<std::int32_t>("event mods");
    e.x = r.Get<double>("event x");
    e.y = r.Get<double>("event y");
  }
  const auto scene = r.GetBytes(r.Remaining(), "scene");
  u.scene.assign(scene.begin(), scene.end());
  return u;
}

FrameSize FrameSizeOf(const net::Message& message) {
  net::ExpectType(message, net::MessageType::SceneUpdate);
  ByteReader r(message.payload, "SceneUpdate message");
  (void)r.Get<std::uint8_t>("flags");
  return readSize(r);
}

net::Message PackFrameDone(const std::vector<ReplicaReport>& reports, std::uint64_t frame) {
  ByteWriter w;
  w.Put(std::uint32_t(reports.size()));
  for (const ReplicaReport& r : reports) {
    w.Put(r.rank);
    w.Put(r.sceneHash);
  }
  return net::Message{net::MessageType::FrameDone, frame, w.Take()};
}

std::vector<ReplicaReport> UnpackFrameDone(const net::Message& message) {
  net::ExpectType(message, net::MessageType::FrameDone);
  ByteReader r(message.payload, "FrameDone message");
  const auto n = r.Get<std::uint32_t>("report count");
  if (std::uint64_t(n) * 12 != r.Remaining()) r.Fail("report count " + std::to_string(n) + " does not match the payload");
  std::vector<ReplicaReport> reports(n);
  for (ReplicaReport& rep : reports) {
    rep.rank = r.Get<std::uint32_t>("rank");
    rep.sceneHash = r.Get<std::uint64_t>("scene hash");
  }
  return reports;
}

}  // namespace aura
