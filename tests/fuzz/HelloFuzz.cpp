// The accepting side of the hello fed any messages: it never throws, every
// step is a reply or a refusal, nothing is accepted without the proof of the
// token (which the input cannot hold: it is drawn here per run), and the
// peer it reports never carries a token. The connecting side, too, refuses
// every challenge the input makes.
#include <cstdint>
#include <cstdlib>

#include "core/net/Handshake.h"

namespace {

using namespace aura::net;

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The input is a stream of messages; the decoder frames it as a peer's would.
  Decoder decoder(kMaxHandshakeBytes);
  decoder.Feed(std::span(reinterpret_cast<const std::byte*>(data), size));
  const Nonce secret = NewNonce();
  const std::string token(reinterpret_cast<const char*>(secret.data()), secret.size());
  HelloAcceptor acceptor(Hello{kProtocolVersion, Role::Slave, token, "slave 0"}, {Role::Master, Role::Display});
  HelloConnector connector(Hello{kProtocolVersion, Role::Master, token, "master"});
  Message m;
  while (decoder.Next(m) == DecodeStatus::Complete) {
    // Nor does the connecting side answer a challenge that lacks the proof.
    try {
      connector.Answer(m);
      std::abort();
    } catch (const NetError&) {
    }
    const HelloAcceptor::Step step = acceptor.Next(m);
    check(step.reply.has_value() != step.refusal.has_value());
    check(!step.done);  // the input cannot prove a token drawn after it
    check(acceptor.Peer().token.empty());
    if (step.refusal) break;
    check(step.reply->type == MessageType::Challenge);
  }
  return 0;
}
