// Every payload reader on any bytes: a DecodeError or a value, never a
// crash; a value read writes back to a payload that reads again to the same
// bytes once more (the writers and readers agree).
#include <cstdint>
#include <cstdlib>

#include "core/net/Message.h"

namespace {

using namespace aura::net;

void check(bool ok) {
  if (!ok) std::abort();
}

template <class T>
void roundTrip(const Message& m) {
  T value;
  try {
    value = Unpack<T>(m);
  } catch (const aura::DecodeError&) {
    return;
  }
  const Message again = Pack(value, m.frame);
  const Message third = Pack(Unpack<T>(again), m.frame);  // throws (and so aborts) if it does not read
  check(again.payload == third.payload);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto* bytes = reinterpret_cast<const std::byte*>(data + 1);
  auto make = [&](MessageType type) { return Message{type, 0, std::vector<std::byte>(bytes, bytes + size - 1)}; };
  switch (data[0] % 9) {
    case 0: roundTrip<Hello>(make(MessageType::Hello)); break;
    case 1: roundTrip<Welcome>(make(MessageType::Welcome)); break;
    case 2: roundTrip<Challenge>(make(MessageType::Challenge)); break;
    case 3: roundTrip<Proof>(make(MessageType::Proof)); break;
    case 4: roundTrip<Register>(make(MessageType::Register)); break;
    case 5: roundTrip<Registered>(make(MessageType::Registered)); break;
    case 6: roundTrip<SessionTable>(make(MessageType::SessionTable)); break;
    case 7: roundTrip<AccessPoint>(make(MessageType::AccessPoint)); break;
    case 8:
      try {
        const std::string text = UnpackText(make(MessageType::Refuse));
        check(UnpackText(PackText(MessageType::Refuse, text)) == text);
      } catch (const aura::DecodeError&) {
      }
      break;
  }
  return 0;
}
