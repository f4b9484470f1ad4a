#include "core/net/Message.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace aura::net {
namespace {

std::string hex32(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", unsigned(v));
  return text;
}

Role readRole(ByteReader& r) {
  const auto value = r.Get<std::uint8_t>("role");
  if (value > std::uint8_t(Role::Ars)) r.Fail("role: unknown value " + std::to_string(value));
  return Role(value);
}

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

bool IsKnownType(std::uint16_t type) {
  switch (MessageType(type)) {
    case MessageType::Hello:
    case MessageType::Welcome:
    case MessageType::Refuse:
    case MessageType::Error:
    case MessageType::Bye:
    case MessageType::Register:
    case MessageType::Registered:
    case MessageType::SessionTable:
    case MessageType::QueryAccessPoint:
    case MessageType::AccessPoint:
    case MessageType::SceneUpdate:
    case MessageType::FrameDone:
    case MessageType::Pixels:
    case MessageType::DisplayTiles:
      return true;
  }
  return false;
}

std::string TypeName(MessageType type) {
  switch (type) {
    case MessageType::Hello: return "Hello";
    case MessageType::Welcome: return "Welcome";
    case MessageType::Refuse: return "Refuse";
    case MessageType::Error: return "Error";
    case MessageType::Bye: return "Bye";
    case MessageType::Register: return "Register";
    case MessageType::Registered: return "Registered";
    case MessageType::SessionTable: return "SessionTable";
    case MessageType::QueryAccessPoint: return "QueryAccessPoint";
    case MessageType::AccessPoint: return "AccessPoint";
    case MessageType::SceneUpdate: return "SceneUpdate";
    case MessageType::FrameDone: return "FrameDone";
    case MessageType::Pixels: return "Pixels";
    case MessageType::DisplayTiles: return "DisplayTiles";
  }
  return "type " + std::to_string(unsigned(type));
}

std::string TypeName(std::uint16_t type) { return TypeName(MessageType(type)); }

std::string RoleName(Role role) {
  switch (role) {
    case Role::Master: return "master";
    case Role::Slave: return "slave";
    case Role::Display: return "display";
    case Role::Ars: return "ars";
  }
  return "role " + std::to_string(unsigned(role));
}

std::array<std::byte, kHeaderSize> EncodeHeader(const Message& message) {
  ByteWriter w;
  w.Put(kMagic);
  w.Put(kProtocolVersion);
  w.Put(std::uint16_t(message.type));
  w.Put(std::uint32_t(message.payload.size()));
  w.Put(message.frame);
  w.Put(std::uint32_t(0));  // reserved
  std::array<std::byte, kHeaderSize> header;
  std::copy(w.Bytes().begin(), w.Bytes().end(), header.begin());
  return header;
}

std::vector<std::byte> Encode(const Message& message) {
  const auto header = EncodeHeader(message);
  std::vector<std::byte> bytes(kHeaderSize + message.payload.size());
  std::memcpy(bytes.data(), header.data(), kHeaderSize);
  if (!message.payload.empty()) std::memcpy(bytes.data() + kHeaderSize, message.payload.data(), message.payload.size());
  return bytes;
}

void Hello::Write(ByteWriter& w) const {
  w.Put(version);
  w.Put(std::uint8_t(role));
  w.PutString(token);
  w.PutString(name);
}

Hello Hello::Read(ByteReader& r) {
  Hello h;
  h.version = r.Get<std::uint16_t>("version");
  h.role = readRole(r);
  h.token = r.GetString("token", kMaxTokenLength);
  h.name = r.GetString("name", kMaxNameLength);
  return h;
}

void Welcome::Write(ByteWriter& w) const {
  w.Put(version);
  w.Put(std::uint8_t(role));
  w.PutString(name);
}

Welcome Welcome::Read(ByteReader& r) {
  Welcome h;
  h.version = r.Get<std::uint16_t>("version");
  h.role = readRole(r);
  h.name = r.GetString("name", kMaxNameLength);
  return h;
}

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

bool TokensEqual(const std::string& expected, const std::string& given) {
  // Every byte of `expected` is visited whatever `given` holds, and the
  // differences are OR-ed, so the time says nothing about where they differ.
  unsigned diff = expected.size() == given.size() ? 0u : 1u;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = i < given.size() ? static_cast<unsigned char>(given[i]) : 0u;
    diff |= static_cast<unsigned char>(expected[i]) ^ g;
  }
  return diff == 0;
}

std::optional<std::string> CheckHello(const Message& first, const std::string& token,
                                      std::span<const Role> accepted, Hello& peer) {
  if (first.type != MessageType::Hello) return "expected Hello, got " + TypeName(first.type);
  Hello hello;
  try {
    hello = Unpack<Hello>(first);
  } catch (const DecodeError& e) {
    return std::string("malformed ") + e.what();
  }
  peer = hello;
  peer.token.clear();  // nobody needs it after the check, and it must not reach a log
  if (hello.version != kProtocolVersion)
    return "unsupported protocol version " + std::to_string(hello.version) + " (this side speaks " +
           std::to_string(kProtocolVersion) + ")";
  if (!TokensEqual(token, hello.token)) return std::string("wrong session token");
  if (std::find(accepted.begin(), accepted.end(), hello.role) == accepted.end()) {
    std::string names;
    for (Role r : accepted) names += (names.empty() ? "" : ", ") + RoleName(r);
    return "role " + RoleName(hello.role) + " is not accepted here (accepted: " + names + ")";
  }
  return std::nullopt;
}

void Decoder::Feed(std::span<const std::byte> bytes) {
  if (reason_ != MalformedReason::None) return;
  // A payload in progress takes the bytes directly: large messages are copied once.
  if (haveHeader_ && !complete_ && pendingSize() == 0) {
    const std::size_t n = std::min(bytes.size(), current_.payload.size() - filled_);
    if (n > 0) std::memcpy(current_.payload.data() + filled_, bytes.data(), n);
    filled_ += n;
    complete_ = filled_ == current_.payload.size();
    bytes = bytes.subspan(n);
  }
  if (pos_ > 0 && pos_ == pending_.size()) {
    pending_.clear();
    pos_ = 0;
  }
  pending_.insert(pending_.end(), bytes.begin(), bytes.end());
}

DecodeStatus Decoder::Next(Message& out) {
  // Parsing is lazy, so a limit changed after the previous message (after the
  // hello) applies to the next one even if its bytes had already arrived.
  advance();
  if (reason_ != MalformedReason::None) return DecodeStatus::Malformed;
  if (!complete_) return DecodeStatus::NeedMore;
  out = std::move(current_);
  current_ = Message{};
  haveHeader_ = false;
  complete_ = false;
  filled_ = 0;
  return DecodeStatus::Complete;
}

void Decoder::advance() {
  if (complete_ || reason_ != MalformedReason::None) return;
  if (!haveHeader_) {
    const std::size_t n = pendingSize();
    const std::byte* p = pending_.data() + pos_;
    if (n >= 4 && LoadAt<std::uint32_t>(p) != kMagic)
      return fail(MalformedReason::BadMagic,
                  "bad magic " + hex32(LoadAt<std::uint32_t>(p)) + " (expected " + hex32(kMagic) + ", \"AURA\")");
    if (n >= 6 && LoadAt<std::uint16_t>(p + 4) != kProtocolVersion)
      return fail(MalformedReason::BadVersion, "unsupported protocol version " +
                                                   std::to_string(LoadAt<std::uint16_t>(p + 4)) +
                                                   " (this side speaks " + std::to_string(kProtocolVersion) + ")");
    if (n >= 8 && !IsKnownType(LoadAt<std::uint16_t>(p + 6)))
      return fail(MalformedReason::UnknownType,
                  "unknown message type " + std::to_string(LoadAt<std::uint16_t>(p + 6)));
    // Only a field checked before the bad one may name the message, so the
    // verdict does not depend on how many bytes came with the bad field.
    if (n >= 12 && LoadAt<std::uint32_t>(p + 8) > maxPayload_)
      return fail(MalformedReason::Oversized,
                  "payload of " + std::to_string(LoadAt<std::uint32_t>(p + 8)) + " bytes exceeds the limit of " +
                      std::to_string(maxPayload_) + " bytes",
                  TypeName(LoadAt<std::uint16_t>(p + 6)));
    if (n >= 24 && LoadAt<std::uint32_t>(p + 20) != 0)
      return fail(MalformedReason::BadReserved,
                  "reserved header field is " + hex32(LoadAt<std::uint32_t>(p + 20)) + " (expected 0)",
                  TypeName(LoadAt<std::uint16_t>(p + 6)));
    if (n < kHeaderSize) return;
    current_.type = MessageType(LoadAt<std::uint16_t>(p + 6));
    current_.frame = LoadAt<std::uint64_t>(p + 12);
    current_.payload.assign(LoadAt<std::uint32_t>(p + 8), std::byte{0});
    filled_ = 0;
    haveHeader_ = true;
    pos_ += kHeaderSize;
  }
  const std::size_t n = std::min(pendingSize(), current_.payload.size() - filled_);
  if (n > 0) std::memcpy(current_.payload.data() + filled_, pending_.data() + pos_, n);
  filled_ += n;
  pos_ += n;
  complete_ = filled_ == current_.payload.size();
  if (pos_ == pending_.size()) {
    pending_.clear();
    pos_ = 0;
  } else if (pos_ > (1u << 16) && pos_ > pending_.size() / 2) {
    pending_.erase(pending_.begin(), pending_.begin() + std::ptrdiff_t(pos_));
    pos_ = 0;
  }
}

void Decoder::fail(MalformedReason reason, std::string error, std::string typeName) {
  failedType_ = std::move(typeName);
  reason_ = reason;
  error_ = std::move(error);
  pending_.clear();
  pos_ = 0;
}

std::string Decoder::PartialTypeName() const {
  if (reason_ != MalformedReason::None) return failedType_;
  if (haveHeader_ && !complete_) return TypeName(current_.type);
  if (!complete_ && pendingSize() >= 8) {
    const auto type = LoadAt<std::uint16_t>(pending_.data() + pos_ + 6);
    if (IsKnownType(type)) return TypeName(type);
  }
  return "";
}

std::size_t Decoder::PartialBytes() const {
  return (haveHeader_ && !complete_ ? kHeaderSize + filled_ : 0) + pendingSize();
}

std::size_t Decoder::PartialTotal() const {
  return haveHeader_ && !complete_ ? kHeaderSize + current_.payload.size() : 0;
}

}  // namespace aura::net
