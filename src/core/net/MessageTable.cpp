#include "core/net/Message.h"

#include <array>
#include <cstdint>

namespace aura::net {
namespace {

struct MessageInfo {
  MessageType type;
  std::string_view name;  // as logs and errors print it
  std::size_t maxPayload = SIZE_MAX;  // the type's own limit, under the receiver's
};

// Every message type, once: a type missing here is unknown to the decoder.
// docs/protocol.md describes each payload.
constexpr std::array kMessages{
    MessageInfo{MessageType::Hello, "Hello"},
    MessageInfo{MessageType::Welcome, "Welcome"},
    MessageInfo{MessageType::Refuse, "Refuse"},
    MessageInfo{MessageType::Error, "Error"},
    MessageInfo{MessageType::Bye, "Bye"},
    MessageInfo{MessageType::Challenge, "Challenge"},
    MessageInfo{MessageType::Proof, "Proof"},
    MessageInfo{MessageType::Heartbeat, "Heartbeat", 0},
    MessageInfo{MessageType::Register, "Register"},
    MessageInfo{MessageType::Registered, "Registered"},
    MessageInfo{MessageType::SessionTable, "SessionTable"},
    MessageInfo{MessageType::QueryAccessPoint, "QueryAccessPoint"},
    MessageInfo{MessageType::AccessPoint, "AccessPoint"},
    MessageInfo{MessageType::SceneUpdate, "SceneUpdate"},
    MessageInfo{MessageType::FrameDone, "FrameDone"},
    MessageInfo{MessageType::Pixels, "Pixels"},
    MessageInfo{MessageType::DisplayTiles, "DisplayTiles"},
    MessageInfo{MessageType::DisplayTilesLz4, "DisplayTilesLz4"},
    MessageInfo{MessageType::DisplayInput, "DisplayInput"},
    MessageInfo{MessageType::FrameInput, "FrameInput"},
    MessageInfo{MessageType::Screenshot, "Screenshot"},
};

const MessageInfo* find(std::uint16_t type) {
  for (const MessageInfo& m : kMessages)
    if (std::uint16_t(m.type) == type) return &m;
  return nullptr;
}

}  // namespace

bool IsKnownType(std::uint16_t type) { return find(type) != nullptr; }

std::size_t TypePayloadLimit(std::uint16_t type) {
  const MessageInfo* m = find(type);
  return m ? m->maxPayload : SIZE_MAX;
}

std::string TypeName(std::uint16_t type) {
  const MessageInfo* m = find(type);
  return m ? std::string(m->name) : "type " + std::to_string(type);
}

std::string TypeName(MessageType type) { return TypeName(std::uint16_t(type)); }

}  // namespace aura::net
