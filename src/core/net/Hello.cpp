// The hello every connection opens with: Hello, Challenge, Proof and
// Welcome, the roles, and both sides of the proof of the token (Handshake.h).
#include "core/net/Handshake.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/rand.h>

#include <algorithm>
#include <cstring>

namespace aura::net {
namespace {

Role readRole(ByteReader& r) {
  const auto value = r.Get<std::uint8_t>("role");
  if (value > std::uint8_t(Role::Ars)) r.Fail("role: unknown value " + std::to_string(value));
  return Role(value);
}

// Hello, Challenge and Welcome open with the protocol version and the sender's role.
void writeOpening(ByteWriter& w, std::uint16_t version, Role role) {
  w.Put(version);
  w.Put(std::uint8_t(role));
}

void readOpening(ByteReader& r, std::uint16_t& version, Role& role) {
  version = r.Get<std::uint16_t>("version");
  role = readRole(r);
}

template <std::size_t N>
void readArray(ByteReader& r, std::array<std::byte, N>& out, const char* field) {
  const auto b = r.GetBytes(N, field);
  std::copy(b.begin(), b.end(), out.begin());
}

std::string versionMismatch(std::uint16_t version) {
  return "unsupported protocol version " + std::to_string(version) + " (this side speaks " +
         std::to_string(kProtocolVersion) + ")";
}

}  // namespace

std::string RoleName(Role role) {
  switch (role) {
    case Role::Master: return "master";
    case Role::Slave: return "slave";
    case Role::Display: return "display";
    case Role::Ars: return "ars";
  }
  return "role " + std::to_string(unsigned(role));
}

void Hello::Write(ByteWriter& w) const {
  writeOpening(w, version, role);
  w.PutString(name);
  w.PutBytes(nonce);
}

Hello Hello::Read(ByteReader& r) {
  Hello h;
  readOpening(r, h.version, h.role);
  if (h.version != kProtocolVersion) {
    r.GetBytes(r.Remaining(), "rest");  // another version's fields: not ours to read
    return h;
  }
  h.name = r.GetString("name", kMaxNameLength);
  readArray(r, h.nonce, "nonce");
  return h;
}

void Challenge::Write(ByteWriter& w) const {
  writeOpening(w, version, role);
  w.PutString(name);
  w.PutBytes(nonce);
  w.PutBytes(proof);
}

Challenge Challenge::Read(ByteReader& r) {
  Challenge c;
  readOpening(r, c.version, c.role);
  c.name = r.GetString("name", kMaxNameLength);
  readArray(r, c.nonce, "nonce");
  readArray(r, c.proof, "proof");
  return c;
}

void Proof::Write(ByteWriter& w) const { w.PutBytes(proof); }

Proof Proof::Read(ByteReader& r) {
  Proof p;
  readArray(r, p.proof, "proof");
  return p;
}

void Welcome::Write(ByteWriter& w) const {
  writeOpening(w, version, role);
  w.PutString(name);
}

Welcome Welcome::Read(ByteReader& r) {
  Welcome h;
  readOpening(r, h.version, h.role);
  h.name = r.GetString("name", kMaxNameLength);
  return h;
}

Nonce NewNonce() {
  Nonce n;
  if (RAND_bytes(reinterpret_cast<unsigned char*>(n.data()), int(n.size())) != 1)
    throw NetError("hello: cannot draw a random nonce");
  return n;
}

Digest ProveToken(const std::string& token, Side side, Role connecting, Role accepting, const Nonce& connectNonce,
                  const Nonce& acceptNonce) {
  ByteWriter w;
  const std::string label = side == Side::Accepting ? "aura accept" : "aura connect";
  w.PutBytes(std::as_bytes(std::span(label.data(), label.size())));
  w.Put(std::uint8_t(connecting));
  w.Put(std::uint8_t(accepting));
  w.PutBytes(connectNonce);
  w.PutBytes(acceptNonce);
  const std::vector<std::byte> text = w.Take();
  Digest out{};
  unsigned length = 0;
  // An empty token is a valid (if public) HMAC key: "no token" runs the same exchange.
  static const unsigned char kEmpty = 0;
  const auto* key = token.empty() ? &kEmpty : reinterpret_cast<const unsigned char*>(token.data());
  if (!HMAC(EVP_sha256(), key, int(token.size()), reinterpret_cast<const unsigned char*>(text.data()), text.size(),
            reinterpret_cast<unsigned char*>(out.data()), &length) ||
      length != out.size())
    throw NetError("hello: HMAC-SHA256 failed");
  return out;
}

bool DigestsEqual(const Digest& a, const Digest& b) { return CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0; }

HelloAcceptor::HelloAcceptor(Hello self, std::vector<Role> accepts)
    : self_(std::move(self)), accepts_(std::move(accepts)) {}

HelloAcceptor::Step HelloAcceptor::Next(const Message& m) {
  Step step;
  if (challenged_ && m.type == MessageType::Refuse) {
    // The peer found our proof wrong: it holds another token.
    step.refusal = "wrong session token";
    return step;
  }
  const MessageType expected = challenged_ ? MessageType::Proof : MessageType::Hello;
  if (m.type != expected) {
    step.refusal = "expected " + TypeName(expected) + ", got " + TypeName(m.type);
    return step;
  }
  try {
    if (!challenged_) {
      peer_ = Unpack<Hello>(m);
    } else {
      const Proof proof = Unpack<Proof>(m);
      const Digest want = ProveToken(self_.token, Side::Connecting, peer_.role, self_.role, peer_.nonce, nonce_);
      if (!DigestsEqual(want, proof.proof)) {
        step.refusal = "wrong session token";
        return step;
      }
      step.reply = Pack(Welcome{kProtocolVersion, self_.role, self_.name});
      step.done = true;
      return step;
    }
  } catch (const DecodeError& e) {
    step.refusal = std::string("malformed ") + e.what();
    return step;
  }
  peer_.token.clear();
  if (peer_.version != kProtocolVersion) {
    step.refusal = versionMismatch(peer_.version);
    return step;
  }
  if (std::find(accepts_.begin(), accepts_.end(), peer_.role) == accepts_.end()) {
    std::string names;
    for (Role r : accepts_) names += (names.empty() ? "" : ", ") + RoleName(r);
    step.refusal = "role " + RoleName(peer_.role) + " is not accepted here (accepted: " + names + ")";
    return step;
  }
  nonce_ = NewNonce();
  challenged_ = true;
  step.reply = Pack(Challenge{kProtocolVersion, self_.role, self_.name, nonce_,
                              ProveToken(self_.token, Side::Accepting, peer_.role, self_.role, peer_.nonce, nonce_)});
  return step;
}

HelloConnector::HelloConnector(Hello self) : self_(std::move(self)) { self_.nonce = NewNonce(); }

Message HelloConnector::HelloMessage() const { return Pack(self_); }

Message HelloConnector::Answer(const Message& challenge) {
  Challenge c;
  try {
    c = Unpack<Challenge>(challenge);
  } catch (const DecodeError& e) {
    throw NetError(std::string("bad answer to the Hello: ") + e.what());
  }
  peer_ = Hello{c.version, c.role, "", c.name};
  if (c.version != kProtocolVersion) throw NetError("bad answer to the Hello: " + versionMismatch(c.version));
  const Digest want = ProveToken(self_.token, Side::Accepting, self_.role, c.role, self_.nonce, c.nonce);
  if (!DigestsEqual(want, c.proof))
    throw NetError("the peer did not prove the session token (a wrong token, or not an Aura service of this session)");
  return Pack(Proof{ProveToken(self_.token, Side::Connecting, self_.role, c.role, self_.nonce, c.nonce)});
}

}  // namespace aura::net
