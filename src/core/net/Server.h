// An asynchronous message server for long-running services (the ARS, later
// the display server): many sessions on one thread, each past its hello
// check, one handler call per complete message.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/net/Message.h"
#include "core/net/TlsContext.h"

namespace aura {
class PerformanceMonitor;
}

namespace aura::net {

// One accepted peer, past its hello. The methods are thread-safe; the
// object must not outlive its Server.
class Session {
 public:
  virtual ~Session() = default;
  // Queues a message. False if the session is closed or closing, or if the
  // queue would hold more than maxQueuedBytes; then the session is closed
  // with a log line.
  virtual bool Send(Message message) = 0;
  // Queues a Refuse with the reason, then closes as Close() does.
  virtual void Refuse(const std::string& reason) = 0;
  // Closes once the queued messages are written (each write bounded by the
  // timeout). The `closed` handler runs with the reason "closed by us".
  virtual void Close() = 0;
  virtual bool IsOpen() const = 0;

  virtual std::uint64_t Id() const = 0;         // unique within the server
  virtual std::string Peer() const = 0;         // "127.0.0.1:45012"
  virtual std::string Describe() const = 0;     // "127.0.0.1:45012 (slave 2)"
  virtual const Hello& PeerHello() const = 0;   // token cleared
  virtual std::uint64_t BytesSent() const = 0;  // every byte, headers and hello included
  virtual std::uint64_t BytesReceived() const = 0;
};
using SessionPtr = std::shared_ptr<Session>;

struct ServerOptions {
  std::string address = "127.0.0.1";  // the bind address (Server.bind)
  std::uint16_t port = 0;              // 0: an ephemeral port
  Hello self;                          // role and name for the Welcome; token peers must present
  std::vector<Role> accepts;           // roles allowed to connect
  // The whole hello, any gap inside a message and any stalled write.
  std::chrono::milliseconds timeout{5000};
  // Between messages after the hello (from the hello on); 0: unlimited.
  // Peers of the idleExempt roles may stay silent (the display's master
  // only listens).
  std::chrono::milliseconds idleTimeout{0};
  std::vector<Role> idleExempt;
  // Peers of these roles exchange heartbeats (docs/protocol.md, "Heartbeats"):
  // the session sends a Heartbeat when it has sent nothing for timeout / 4,
  // and is closed when nothing at all arrives for the timeout ("silent for
  // 5000 ms"). Heartbeats reach no handler and are no message for the idle
  // and first-message limits.
  std::vector<Role> heartbeat;
  // For services whose peers speak first (the ARS): the first message after
  // the hello must start within this; 0: no such limit.
  std::chrono::milliseconds firstMessageTimeout{0};
  std::size_t maxPayload = 512u << 20;       // Server.maxMessageBytes
  std::size_t maxQueuedBytes = 1u << 30;     // per session, headers included
  // Open sessions, hellos included (Server.maxConnections); a peer beyond it
  // gets a Refuse and is closed at once. 0: unlimited.
  std::size_t maxSessions = 0;
  // Every session over TLS (Server.tls); a peer without TLS gets a plain
  // Refuse, one beyond maxSessions is closed without a word. Null: plain TCP.
  TlsPtr tls;
  std::string logPrefix;                     // e.g. "aura-ars: "
  PerformanceMonitor* monitor = nullptr;     // counts every session's bytes; null: none
};

// Called on the server thread. An exception from a handler is logged and
// closes that session only.
struct ServerHandlers {
  std::function<void(const SessionPtr&)> opened;             // after the Welcome is queued
  std::function<void(const SessionPtr&, Message)> message;   // every message but Bye and Error
  // Once per opened session: "disconnected", "bye", "closed by us",
  // "server stopping" or the error that closed it (already logged).
  std::function<void(const SessionPtr&, const std::string& reason)> closed;
};

// A session is closed, with a log line naming the peer, the message type and
// what was wrong, when it sends a malformed, oversized or wrong-version
// message, does not complete its hello within the timeout, stalls inside a
// message for the timeout, or sends an Error. A refused hello gets a Refuse
// with the reason. Other sessions are not affected.
class Server {
 public:
  Server(ServerOptions options, ServerHandlers handlers);  // binds and listens; NetError if it cannot
  ~Server();  // closes every session without calling handlers; call it after Run() returned
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t Port() const;
  std::string Address() const;  // "127.0.0.1:PORT"

  void Run();   // serves on the calling thread until Stop()
  void Stop();  // thread-safe; closes every session ("server stopping"), then Run() returns
  // Calls onSignal(signal), then Stop(), when one of `signals` arrives.
  // Call before Run(), on the thread that will run it.
  void StopOnSignals(const std::vector<int>& signals, std::function<void(int)> onSignal);
  void Post(std::function<void()> task);  // runs `task` on the server thread; thread-safe
  void Log(const std::string& line) const;  // logPrefix + line on stderr

  struct Impl;  // internal (Server.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace aura::net
