// The frame of every message: the 24-byte header and the incremental
// decoder that checks it field by field.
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

}  // namespace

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

void Decoder::Feed(std::span<const std::byte> bytes) {
  if (reason_ != MalformedReason::None) return;
  // A payload in progress takes the bytes directly: large messages are copied once.
  if (haveHeader_ && !complete_ && pendingSize() == 0) {
    const std::size_t n = std::min(bytes.size(), expected_ - current_.payload.size());
    take(bytes.data(), n);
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
  expected_ = 0;
  return DecodeStatus::Complete;
}

void Decoder::advance() {
  if (complete_ || reason_ != MalformedReason::None) return;
  if (!haveHeader_) {
    const std::size_t n = pendingSize();
    const std::byte* p = pending_.data() + pos_;
    // A TLS record (handshake, version 3.x) from a peer with Server.tls="on".
    if (n >= 4 && p[0] == std::byte{0x16} && p[1] == std::byte{0x03})
      return fail(MalformedReason::BadMagic, "a TLS handshake, not an Aura message: the peer has Server.tls=\"on\", "
                                             "this side has it off");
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
    const std::size_t limit = n >= 8 ? std::min(maxPayload_, TypePayloadLimit(LoadAt<std::uint16_t>(p + 6))) : 0;
    if (n >= 12 && LoadAt<std::uint32_t>(p + 8) > limit)
      return fail(MalformedReason::Oversized,
                  "payload of " + std::to_string(LoadAt<std::uint32_t>(p + 8)) + " bytes exceeds the limit of " +
                      std::to_string(limit) + " bytes",
                  TypeName(LoadAt<std::uint16_t>(p + 6)));
    if (n >= 24 && LoadAt<std::uint32_t>(p + 20) != 0)
      return fail(MalformedReason::BadReserved,
                  "reserved header field is " + hex32(LoadAt<std::uint32_t>(p + 20)) + " (expected 0)",
                  TypeName(LoadAt<std::uint16_t>(p + 6)));
    if (n < kHeaderSize) return;
    current_.type = MessageType(LoadAt<std::uint16_t>(p + 6));
    current_.frame = LoadAt<std::uint64_t>(p + 12);
    expected_ = LoadAt<std::uint32_t>(p + 8);
    current_.payload.clear();
    haveHeader_ = true;
    pos_ += kHeaderSize;
  }
  const std::size_t n = std::min(pendingSize(), expected_ - current_.payload.size());
  take(pending_.data() + pos_, n);
  pos_ += n;
  if (pos_ == pending_.size()) {
    pending_.clear();
    pos_ = 0;
  } else if (pos_ > (1u << 16) && pos_ > pending_.size() / 2) {
    pending_.erase(pending_.begin(), pending_.begin() + std::ptrdiff_t(pos_));
    pos_ = 0;
  }
}

void Decoder::take(const std::byte* p, std::size_t n) {
  // The payload grows with the bytes that arrived (doubling, never past the
  // declared length), not with the length a header declares: a header alone
  // must not make the receiver allocate up to the payload limit.
  std::vector<std::byte>& payload = current_.payload;
  if (payload.size() + n > payload.capacity())
    payload.reserve(std::min(expected_, std::max(payload.size() + n, 2 * payload.capacity())));
  payload.insert(payload.end(), p, p + n);
  complete_ = payload.size() == expected_;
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
  return (haveHeader_ && !complete_ ? kHeaderSize + current_.payload.size() : 0) + pendingSize();
}

std::size_t Decoder::PartialTotal() const {
  return haveHeader_ && !complete_ ? kHeaderSize + expected_ : 0;
}

}  // namespace aura::net
