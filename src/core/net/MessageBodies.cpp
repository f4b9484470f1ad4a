// The typed payloads past the hello (Text, Register, Registered,
// SessionTable, AccessPoint) and the checks of a message's type.
#include "core/net/Message.h"

namespace aura::net {
namespace {

std::uint16_t readPort(ByteReader& r) {
  const auto port = r.Get<std::uint16_t>("port");
  if (port == 0) r.Fail("port: 0 is not a port");
  return port;
}

std::string readHost(ByteReader& r) {
  std::string host = r.GetString("host", kMaxHostLength);
  if (host.empty()) r.Fail("host: empty");
  return host;
}

}  // namespace

void Text::Write(ByteWriter& w) const { w.PutString(text); }

Text Text::Read(ByteReader& r) { return Text{r.GetString("text", kMaxTextLength)}; }

void Register::Write(ByteWriter& w) const {
  w.PutString(host);
  w.Put(port);
  w.Put(rankHint);
  w.Put(pixelPort);
}

Register Register::Read(ByteReader& r) {
  Register m;
  m.host = r.GetString("host", kMaxHostLength);  // "": the address the registration comes from
  m.port = readPort(r);
  m.rankHint = r.Get<std::int32_t>("rank hint");
  if (m.rankHint < -1) r.Fail("rank hint: " + std::to_string(m.rankHint) + " (expected -1 for none, or a rank)");
  m.pixelPort = r.Get<std::uint16_t>("pixel port");
  return m;
}

void Registered::Write(ByteWriter& w) const {
  w.Put(rank);
  w.Put(worldSize);
}

Registered Registered::Read(ByteReader& r) {
  Registered m;
  m.rank = r.Get<std::uint32_t>("rank");
  m.worldSize = r.Get<std::uint32_t>("world size");
  if (m.rank >= m.worldSize)
    r.Fail("rank " + std::to_string(m.rank) + " is not below the world size " + std::to_string(m.worldSize));
  return m;
}

void SessionTable::Write(ByteWriter& w) const {
  w.Put(std::uint32_t(slaves.size()));
  for (std::size_t i = 0; i < slaves.size(); ++i) {
    w.PutString(slaves[i].host);
    w.Put(slaves[i].port);
    w.Put(i < pixelPorts.size() ? pixelPorts[i] : std::uint16_t(0));
  }
}

SessionTable SessionTable::Read(ByteReader& r) {
  SessionTable m;
  const auto n = r.Get<std::uint32_t>("world size");
  // Each entry takes at least 9 bytes, so a bogus count cannot make us reserve much.
  if (n == 0 || n > r.Remaining() / 9) r.Fail("world size: " + std::to_string(n) + " does not match the payload");
  m.slaves.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    Endpoint e;
    e.host = readHost(r);
    e.port = readPort(r);
    m.slaves.push_back(std::move(e));
    m.pixelPorts.push_back(r.Get<std::uint16_t>("pixel port"));
  }
  return m;
}

void AccessPoint::Write(ByteWriter& w) const {
  w.PutString(endpoint.host);
  w.Put(endpoint.port);
  w.Put(worldSize);
}

AccessPoint AccessPoint::Read(ByteReader& r) {
  AccessPoint m;
  m.endpoint.host = readHost(r);
  m.endpoint.port = readPort(r);
  m.worldSize = r.Get<std::uint32_t>("world size");
  if (m.worldSize == 0) r.Fail("world size: 0");
  return m;
}

Message PackText(MessageType type, const std::string& text) {
  ByteWriter w;
  Text{text.substr(0, kMaxTextLength)}.Write(w);
  return Message{type, 0, w.Take()};
}

void ExpectType(const Message& message, MessageType type) {
  if (message.type != type) throw DecodeError("expected " + TypeName(type) + ", got " + TypeName(message.type));
}

std::string UnpackText(const Message& message) {
  if (message.type != MessageType::Refuse && message.type != MessageType::Error)
    throw DecodeError("expected Refuse or Error, got " + TypeName(message.type));
  ByteReader r(message.payload, TypeName(message.type) + " message");
  Text t = Text::Read(r);
  r.ExpectEnd();
  return t.text;
}

}  // namespace aura::net
