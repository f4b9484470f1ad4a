// The hello every connection opens with (docs/protocol.md, "Hello and
// refusal"): each side proves that it holds the session token with an
// HMAC-SHA256 over a nonce from either side, so the token never crosses the
// wire and a side that does not hold it learns nothing it could replay.
//
//   connecting side                      accepting side
//   Hello {version, role, name, nonce c}  ->
//                                        <-  Challenge {version, role, name, nonce a, proof A}
//   (checks A)  Proof {proof C}           ->
//                                        <-  Welcome (or Refuse "wrong session token")
//
// A = HMAC(token, "aura accept" | roles | c | a), C = HMAC(token, "aura
// connect" | roles | c | a): each side's proof is bound to its direction and
// to both nonces, so neither can be reflected or replayed.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/net/Message.h"

namespace aura::net {

Nonce NewNonce();  // from the OS's random source; NetError if it fails
enum class Side { Connecting, Accepting };
Digest ProveToken(const std::string& token, Side side, Role connecting, Role accepting, const Nonce& connectNonce,
                  const Nonce& acceptNonce);
bool DigestsEqual(const Digest& a, const Digest& b);  // in constant time

// The accepting side, one message at a time: the Hello, then the Proof.
class HelloAcceptor {
 public:
  // self.token is the session token; `accepts` the roles allowed in.
  HelloAcceptor(Hello self, std::vector<Role> accepts);

  struct Step {
    std::optional<Message> reply;       // to send: the Challenge, or the Welcome when done
    std::optional<std::string> refusal;  // send it as a Refuse and close
    bool done = false;                   // the peer proved the token: the hello is complete
  };
  Step Next(const Message& m);
  const Hello& Peer() const { return peer_; }  // as far as its Hello was read; token empty

 private:
  Hello self_;
  std::vector<Role> accepts_;
  Hello peer_;
  Nonce nonce_{};
  bool challenged_ = false;
};

// The connecting side: Hello() to send first, then Answer() to the Challenge.
class HelloConnector {
 public:
  explicit HelloConnector(Hello self);
  Message HelloMessage() const;
  // The Proof to send. Throws NetError "<what>" if the challenge is
  // malformed or its proof is wrong: the peer does not hold the token.
  Message Answer(const Message& challenge);
  const Hello& Peer() const { return peer_; }  // from the Challenge

 private:
  Hello self_;
  Hello peer_;
};

}  // namespace aura::net
