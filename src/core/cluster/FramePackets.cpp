#include "core/cluster/FramePackets.h"

#include "core/base/Lz4.h"
#include "core/compositing/Communicator.h"

namespace aura {
namespace {

constexpr std::uint32_t kMaxEvents = 1u << 16;
constexpr const char* kDisplayTiles = "DisplayTiles message";
// 4 x u32 rank, world size, width, height, u8 format, u32 tile count.
constexpr std::size_t kPieceHeaderBytes = 21;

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

void writeEvents(ByteWriter& w, const std::vector<InputEvent>& events) {
  w.Put(std::uint32_t(events.size()));
  for (const InputEvent& e : events) {
    w.Put(e.kind);
    w.Put(std::int32_t(e.key));
    w.Put(std::int32_t(e.action));
    w.Put(std::int32_t(e.mods));
    w.Put(e.x);
    w.Put(e.y);
    w.Put(e.time);
  }
}

std::vector<InputEvent> readEvents(ByteReader& r, std::uint32_t min, std::uint32_t max) {
  const auto n = r.Get<std::uint32_t>("event count");
  if (n < min || n > max)
    r.Fail("event count " + std::to_string(n) + " outside " + std::to_string(min) + ".." + std::to_string(max));
  // Each event takes 37 bytes: a count beyond what the payload holds fails
  // before anything is allocated for it.
  if (r.Remaining() < std::size_t(n) * 37) r.Fail("event count " + std::to_string(n) + " exceeds the payload");
  std::vector<InputEvent> events(n);
  for (InputEvent& e : events) {
    e.kind = r.Get<InputEvent::Kind>("event kind");
    if (std::uint8_t(e.kind) > std::uint8_t(InputEvent::Kind::Close)) r.Fail("event kind: unknown");
    e.key = r.Get<std::int32_t>("event key");
    e.action = r.Get<std::int32_t>("event action");
    e.mods = r.Get<std::int32_t>("event mods");
    e.x = r.Get<double>("event x");
    e.y = r.Get<double>("event y");
    e.time = r.Get<double>("event time");
  }
  return events;
}

}  // namespace

net::Message PackFrameUpdate(const FrameUpdate& update, std::uint64_t frame) {
  ByteWriter w;
  w.Put<std::uint8_t>(update.verify ? 1 : 0);
  w.Put(update.size.width);
  w.Put(update.size.height);
  writeEvents(w, update.events);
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
  u.events = readEvents(r, 0, kMaxEvents);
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

std::size_t DisplayTilesBytes(const DisplayPiece& piece) {
  std::size_t bytes = kPieceHeaderBytes;
  for (const Tile& tile : piece.tiles) bytes += TileWireBytes(tile);
  return bytes;
}

net::Message PackDisplayTiles(const DisplayPiece& piece, std::uint64_t frame, Compress compress) {
  ByteWriter w;
  // Reserved whole, so that the frame's pixels are copied in once and a
  // communicator's trailer (kSendSpare) fits behind them without moving them.
  w.Reserve(DisplayTilesBytes(piece) + kSendSpare);
  w.Put(piece.rank);
  w.Put(piece.worldSize);
  w.Put(piece.width);
  w.Put(piece.height);
  w.Put(std::uint8_t(piece.format));
  w.Put(std::uint32_t(piece.tiles.size()));
  for (const Tile& tile : piece.tiles) WriteTile(w, tile);
  if (compress == Compress::Lz4) return net::Message{net::MessageType::DisplayTilesLz4, frame, Lz4Compress(w.Take())};
  return net::Message{net::MessageType::DisplayTiles, frame, w.Take()};
}

net::Message PackDisplayTilesAuto(const DisplayPiece& piece, std::uint64_t frame, LinkModel& links,
                                  std::optional<double> rate) {
  net::Message dense = PackDisplayTiles(piece, frame);
  if (!links.ShouldCompress(LinkModel::kDisplayLink, dense.payload.size(), rate)) return dense;
  return net::Message{net::MessageType::DisplayTilesLz4, frame, links.Compress(LinkModel::kDisplayLink, dense.payload)};
}

DisplayPiece UnpackDisplayTiles(const net::Message& message, std::size_t maxBytes) {
  std::vector<std::byte> decompressed;
  if (message.type == net::MessageType::DisplayTilesLz4)
    decompressed = Lz4Decompress(message.payload, maxBytes, kDisplayTiles);
  else
    net::ExpectType(message, net::MessageType::DisplayTiles);
  ByteReader r(message.type == net::MessageType::DisplayTilesLz4 ? decompressed : message.payload, kDisplayTiles);
  DisplayPiece piece;
  piece.rank = r.Get<std::uint32_t>("rank");
  piece.worldSize = r.Get<std::uint32_t>("world size");
  piece.width = r.Get<std::uint32_t>("width");
  piece.height = r.Get<std::uint32_t>("height");
  const auto format = r.Get<std::uint8_t>("format");
  if (format > std::uint8_t(Image::Format::RGBA32F)) r.Fail("format: unknown value " + std::to_string(format));
  piece.format = Image::Format(format);
  const auto count = r.Get<std::uint32_t>("tile count");
  // Checked before reserving, so a hostile count cannot make us allocate.
  if (count > r.Remaining() / kTileHeaderBytes)
    r.Fail("tile count: " + std::to_string(count) + " tiles need more than the " + std::to_string(r.Remaining()) +
           " bytes left");
  piece.tiles.reserve(count);
  const std::string prefix = std::string(kDisplayTiles) + ": ";
  for (std::uint32_t i = 0; i < count; ++i) {
    try {
      piece.tiles.push_back(ReadTile(r));
    } catch (const DecodeError& e) {
      // ReadTile names the field; put the tile's index in front of it.
      std::string text = e.what();
      if (text.starts_with(prefix)) text.erase(0, prefix.size());
      throw DecodeError(prefix + "tile " + std::to_string(i) + ": " + text);
    }
  }
  r.ExpectEnd();
  return piece;
}

net::Message PackDisplayInput(const std::vector<InputEvent>& events) {
  ByteWriter w;
  writeEvents(w, events);
  return net::Message{net::MessageType::DisplayInput, 0, w.Take()};
}

std::vector<InputEvent> UnpackDisplayInput(const net::Message& message) {
  net::ExpectType(message, net::MessageType::DisplayInput);
  ByteReader r(message.payload, "DisplayInput message");
  std::vector<InputEvent> events = readEvents(r, 1, kMaxDisplayInputEvents);
  r.ExpectEnd();
  return events;
}

net::Message PackFrameInput(const std::vector<double>& times, std::uint64_t frame) {
  ByteWriter w;
  w.Put(std::uint32_t(times.size()));
  for (double t : times) w.Put(t);
  return net::Message{net::MessageType::FrameInput, frame, w.Take()};
}

std::vector<double> UnpackFrameInput(const net::Message& message) {
  net::ExpectType(message, net::MessageType::FrameInput);
  ByteReader r(message.payload, "FrameInput message");
  const auto n = r.Get<std::uint32_t>("time count");
  if (n > kMaxFrameInputTimes)
    r.Fail("time count " + std::to_string(n) + " exceeds " + std::to_string(kMaxFrameInputTimes));
  std::vector<double> times(n);
  for (double& t : times) t = r.Get<double>("time");
  r.ExpectEnd();
  return times;
}

}  // namespace aura
