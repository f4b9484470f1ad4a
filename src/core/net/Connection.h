// Blocking message connections with a timeout on every wait, for clients and
// simple peers (the ARS client, the master's transmit, slave forwarding).
// Long-running services use Server instead.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/net/Message.h"
#include "core/net/TlsContext.h"

namespace aura {
class PerformanceMonitor;
}

namespace aura::net {

// One TCP connection past its hello. Not thread-safe: one thread at a time.
// Every failure is a NetError whose text starts with the peer
// ("127.0.0.1:7700 (aura-ars): receive timed out after 200 ms"). A failed
// Send, a malformed message or a closed peer leaves the connection closed; a
// receive timeout leaves it open (the bytes read so far are kept).
class Connection {
 public:
  // Connects, runs the TLS handshake if `tls` is set, sends `self` as the
  // Hello and waits for the Welcome, all within `timeout`. `maxPayload`
  // limits every later incoming message.
  static std::unique_ptr<Connection> Connect(const std::string& host, std::uint16_t port, const Hello& self,
                                             std::chrono::milliseconds timeout, std::size_t maxPayload,
                                             TlsPtr tls = nullptr);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Writes the whole message; fails if the peer takes no byte for Timeout().
  void Send(const Message& message);
  // The next message; fails if no byte arrives for Timeout(), if the peer
  // closes, sends a malformed message, a Refuse or an Error (its text is
  // in what()). A Bye is returned; the peer closes after it.
  Message Receive();
  // Like Receive(), but nothing if no message starts within `wait` (0 polls).
  // Neither returns a Heartbeat.
  std::optional<Message> Poll(std::chrono::milliseconds wait);
  // Sends Bye (best effort, without waiting) and closes. Idempotent.
  void Close();
  bool IsOpen() const;

  std::string Peer() const;           // "127.0.0.1:7700"
  std::string Describe() const;       // "127.0.0.1:7700 (aura-ars)", as in error texts
  const Hello& PeerHello() const;     // the peer's Hello (or Welcome), token cleared
  std::uint64_t BytesSent() const;    // every byte written, headers and hello included
  std::uint64_t BytesReceived() const;
  // The kernel's latest measure of the bytes per second this connection
  // delivers to the peer (Linux TCP_INFO's delivery rate, from the ACKs);
  // nothing before any data was acknowledged or where the kernel has none.
  std::optional<double> DeliveryRate() const;
  // Also adds every later byte to `monitor`'s counters (null: stop).
  void SetMonitor(PerformanceMonitor* monitor);
  std::chrono::milliseconds Timeout() const;
  void SetTimeout(std::chrono::milliseconds timeout);
  // For a long-lived link whose other end does the same (docs/protocol.md,
  // "Heartbeats"): from now on a thread of this connection sends a
  // Heartbeat whenever nothing went out for silence / 4, so a busy owner
  // still is heard, and a receive fails when no byte at all arrives for
  // `silence` ("127.0.0.1:7801 (master): silent for 5000 ms"), however long
  // Timeout() lets it wait for the next message. Once; the rest of the
  // connection stays single-threaded. Over TLS it does nothing yet, and the
  // waits keep only their Timeout() (docs/protocol.md).
  void StartHeartbeat(std::chrono::milliseconds silence);

  struct Impl;  // internal, for Listener

 private:
  friend class Listener;
  explicit Connection(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A listening socket that hands out connections whose peer passed the hello
// check: the Hello's token equals self.token (compared in constant time) and
// its role is one of `accepts`. A refused peer gets a Refuse with the reason
// and Accept() throws a NetError "refused 127.0.0.1:45012 (slave 2): wrong
// session token", so the caller can log it and accept again.
class Listener {
 public:
  // Binds `address`:`port` (0: an ephemeral port). `timeout` bounds each
  // accepted peer's TLS handshake (with `tls`) and hello together, and
  // becomes the connection's timeout. With `tls`, a peer without TLS gets a
  // plain Refuse (kTlsRequired, Stream.h).
  Listener(const std::string& address, std::uint16_t port, Hello self, std::vector<Role> accepts,
           std::chrono::milliseconds timeout, std::size_t maxPayload, TlsPtr tls = nullptr);
  ~Listener();
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  std::uint16_t Port() const;
  std::string Address() const;  // "127.0.0.1:PORT"
  // Waits up to `timeout` for a peer, then runs its hello.
  std::unique_ptr<Connection> Accept(std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aura::net
