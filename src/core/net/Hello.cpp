// The hello every connection opens with: Hello and Welcome, the roles and
// the accepting side's check of the token and role.
#include "core/net/Message.h"

#include <algorithm>

namespace aura::net {
namespace {

Role readRole(ByteReader& r) {
  const auto value = r.Get<std::uint8_t>("role");
  if (value > std::uint8_t(Role::Ars)) r.Fail("role: unknown value " + std::to_string(value));
  return Role(value);
}

// Hello and Welcome both open with the protocol version and the sender's role.
void writeOpening(ByteWriter& w, std::uint16_t version, Role role) {
  w.Put(version);
  w.Put(std::uint8_t(role));
}

void readOpening(ByteReader& r, std::uint16_t& version, Role& role) {
  version = r.Get<std::uint16_t>("version");
  role = readRole(r);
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
  w.PutString(token);
  w.PutString(name);
}

Hello Hello::Read(ByteReader& r) {
  Hello h;
  readOpening(r, h.version, h.role);
  h.token = r.GetString("token", kMaxTokenLength);
  h.name = r.GetString("name", kMaxNameLength);
  return h;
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

}  // namespace aura::net
