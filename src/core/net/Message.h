// The cluster runtime's wire format: framed messages, their typed payloads,
// the Hello every connection opens with, and an incremental decoder.
// docs/protocol.md is the reference for every byte written here. The code:
// MessageTable.cpp (every type and its name), Framing.cpp (header and
// Decoder), Hello.cpp (Hello, Challenge, Proof, Welcome and both sides of
// the hello, Handshake.h), MessageBodies.cpp (the other payloads).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "aura/Endpoint.h"
#include "core/base/Bytes.h"

namespace aura::net {

// A network failure (connect, timeout, peer closed, malformed message,
// refusal). what() names the peer, the operation or message type and what
// went wrong, e.g. "connect to 127.0.0.1:7700: timed out after 5000 ms".
class NetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t kMagic = 0x41525541;  // the bytes "AURA"
// 3: the token is proven, not sent; input carries its time. 4: Screenshot.
// 5: Heartbeat.
inline constexpr std::uint16_t kProtocolVersion = 5;
inline constexpr std::size_t kHeaderSize = 24;
// The limit of every message before the hello completes (Hello, Welcome,
// Refuse), so an unauthenticated peer cannot make us allocate maxMessageBytes.
inline constexpr std::size_t kMaxHandshakeBytes = 16 * 1024;
inline constexpr std::size_t kMaxNameLength = 1024;
inline constexpr std::size_t kMaxTextLength = 8192;  // Refuse and Error text
inline constexpr std::size_t kMaxHostLength = 255;

// Values 100..199 are reserved for the pixel and compositing messages of the
// sort-last issues; 200..299 for the display server. 0 is never valid.
enum class MessageType : std::uint16_t {
  Hello = 1,             // Hello: the first message of every connection
  Welcome = 2,           // Welcome: the hello was accepted
  Refuse = 3,            // Text: the hello or a request was refused; the sender closes
  Error = 4,             // Text: a fatal error; the sender closes
  Bye = 5,               // empty: orderly close
  Challenge = 6,         // Challenge: the accepting side's nonce and proof of the token
  Proof = 7,             // Proof: the connecting side's proof of the token
  Heartbeat = 8,         // empty: the sender is alive; sent on a quiet long-lived link, never handed to a handler
  Register = 10,         // Register: slave -> ARS
  Registered = 11,       // Registered: ARS -> slave, at once
  SessionTable = 12,     // SessionTable: ARS -> every slave, once all registered
  QueryAccessPoint = 13, // empty: master -> ARS
  AccessPoint = 14,      // AccessPoint: ARS -> master, once the session is complete
  SceneUpdate = 20,      // opaque scene bytes (full graph or delta)
  FrameDone = 22,        // frame number in the header; replica reports (FramePackets.h), pacing ack
  Pixels = 100,          // compositing data between ranks: bytes, then u32 source rank, u32 tag
  DisplayTiles = 200,    // slave -> display: one per rank and frame, the rank's tiles (docs/displayserver.md)
  DisplayTilesLz4 = 201, // the same payload as an LZ4 block (SortLast compress="lz4", core/base/Lz4.h)
  DisplayInput = 202,    // display -> master: input events taken at the display (docs/interactive.md)
  FrameInput = 203,      // master -> display: the times of the display's events the frame in the header applies
  Screenshot = 204,      // master -> display, empty: write the frame in the header as a screenshot once shown
};

bool IsKnownType(std::uint16_t type);
// The largest payload a type may carry whatever the receiver's limit (0 for
// Heartbeat); SIZE_MAX where only the receiver's limit applies.
std::size_t TypePayloadLimit(std::uint16_t type);
std::string TypeName(MessageType type);    // "SceneUpdate"
std::string TypeName(std::uint16_t type);  // "SceneUpdate", or "type 57" if unknown

enum class Role : std::uint8_t { Master = 0, Slave = 1, Display = 2, Ars = 3 };
std::string RoleName(Role role);  // "master", "slave", "display", "ars"

struct Message {
  MessageType type = MessageType::Bye;
  std::uint64_t frame = 0;  // the frame a message belongs to; 0 when none
  std::vector<std::byte> payload;
};

// The 24-byte header of a message, as written on the wire.
std::array<std::byte, kHeaderSize> EncodeHeader(const Message& message);
// Header and payload in one buffer (a copy; Connection sends without one).
std::vector<std::byte> Encode(const Message& message);

// Typed payloads. Each has its MessageType as kType, Write() and Read(); use
// them through Pack() and Unpack().
using Nonce = std::array<std::byte, 32>;
using Digest = std::array<std::byte, 32>;  // HMAC-SHA256

// Of another version only the version and role are read (the rest may
// differ), so that the refusal can say which version the peer speaks.
struct Hello {
  static constexpr MessageType kType = MessageType::Hello;
  std::uint16_t version = kProtocolVersion;
  Role role = Role::Master;
  std::string token;  // the key this side proves with (Handshake.h); never written
  std::string name;   // free-form, e.g. "slave 2"; used in log lines
  Nonce nonce{};
  void Write(ByteWriter& w) const;
  static Hello Read(ByteReader& r);
};

struct Challenge {
  static constexpr MessageType kType = MessageType::Challenge;
  std::uint16_t version = kProtocolVersion;
  Role role = Role::Master;  // the accepting side's
  std::string name;
  Nonce nonce{};
  Digest proof{};
  void Write(ByteWriter& w) const;
  static Challenge Read(ByteReader& r);
};

struct Proof {
  static constexpr MessageType kType = MessageType::Proof;
  Digest proof{};
  void Write(ByteWriter& w) const;
  static Proof Read(ByteReader& r);
};

struct Welcome {
  static constexpr MessageType kType = MessageType::Welcome;
  std::uint16_t version = kProtocolVersion;
  Role role = Role::Master;  // the accepting side's role
  std::string name;          // the accepting side's name
  void Write(ByteWriter& w) const;
  static Welcome Read(ByteReader& r);
};

// The payload of Refuse and Error.
struct Text {
  std::string text;
  void Write(ByteWriter& w) const;
  static Text Read(ByteReader& r);
};

struct Register {
  static constexpr MessageType kType = MessageType::Register;
  std::string host;  // where the slave's peers reach it; "": the address the ARS sees it come from
  std::uint16_t port = 0;
  std::int32_t rankHint = -1;  // -1: any rank
  std::uint16_t pixelPort = 0;  // where its compositing peers reach it, on `host`; 0: none
  void Write(ByteWriter& w) const;
  static Register Read(ByteReader& r);
};

struct Registered {
  static constexpr MessageType kType = MessageType::Registered;
  std::uint32_t rank = 0;
  std::uint32_t worldSize = 0;
  void Write(ByteWriter& w) const;
  static Registered Read(ByteReader& r);
};

struct SessionTable {
  static constexpr MessageType kType = MessageType::SessionTable;
  std::vector<Endpoint> slaves;  // indexed by rank; size() is the world size
  std::vector<std::uint16_t> pixelPorts;  // by rank, as registered (empty when written: all 0)
  void Write(ByteWriter& w) const;
  static SessionTable Read(ByteReader& r);
};

struct AccessPoint {
  static constexpr MessageType kType = MessageType::AccessPoint;
  Endpoint endpoint;  // rank 0
  std::uint32_t worldSize = 0;
  void Write(ByteWriter& w) const;
  static AccessPoint Read(ByteReader& r);
};

template <class T>
Message Pack(const T& body, std::uint64_t frame = 0) {
  ByteWriter w;
  body.Write(w);
  return Message{T::kType, frame, w.Take()};
}
Message PackText(MessageType type, const std::string& text);  // Refuse or Error

// Throws DecodeError: "<Type> message: <field>: <what>", or
// "expected Registered, got Refuse" for a message of another type.
void ExpectType(const Message& message, MessageType type);
template <class T>
T Unpack(const Message& message) {
  ExpectType(message, T::kType);
  ByteReader r(message.payload, TypeName(T::kType) + " message");
  T body = T::Read(r);
  r.ExpectEnd();
  return body;
}
std::string UnpackText(const Message& message);  // Refuse or Error

enum class DecodeStatus { Complete, NeedMore, Malformed };
enum class MalformedReason { None, BadMagic, BadVersion, UnknownType, Oversized, BadReserved };

// Turns a byte stream into messages. Feed it chunks of any size; Next()
// answers the same for the same bytes however they were split. The header is
// checked field by field as soon as each field has arrived, so garbage is
// rejected after four bytes. Malformed is final.
class Decoder {
 public:
  explicit Decoder(std::size_t maxPayload) : maxPayload_(maxPayload) {}

  void Feed(std::span<const std::byte> bytes);
  // Complete: `out` holds the next message. NeedMore: feed more bytes.
  // Malformed: Error() says why.
  DecodeStatus Next(Message& out);

  MalformedReason Reason() const { return reason_; }
  const std::string& Error() const { return error_; }
  // The message being decoded: its type name once known ("" before, or if
  // unknown), bytes so far and total bytes (0 until its header is complete).
  std::string PartialTypeName() const;
  std::size_t PartialBytes() const;
  std::size_t PartialTotal() const;
  bool InProgress() const { return PartialBytes() > 0; }
  // Bytes held for the message being decoded and those after it (buffer
  // capacity): what the bytes that arrived cost, never the declared length.
  std::size_t BufferedCapacity() const { return pending_.capacity() + current_.payload.capacity(); }

  void SetMaxPayload(std::size_t maxPayload) { maxPayload_ = maxPayload; }
  std::size_t MaxPayload() const { return maxPayload_; }

 private:
  void advance();
  std::size_t pendingSize() const { return pending_.size() - pos_; }
  void fail(MalformedReason reason, std::string error, std::string typeName = "");
  void take(const std::byte* p, std::size_t n);  // appends n bytes to the payload

  std::size_t maxPayload_;
  std::string failedType_;          // type name of the malformed message, if known
  std::vector<std::byte> pending_;  // bytes not yet consumed, from pos_
  std::size_t pos_ = 0;
  bool haveHeader_ = false;
  bool complete_ = false;
  Message current_;
  std::size_t expected_ = 0;  // current_'s declared payload size; its payload holds what arrived
  MalformedReason reason_ = MalformedReason::None;
  std::string error_;
};

}  // namespace aura::net
