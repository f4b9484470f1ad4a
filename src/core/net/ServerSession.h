// The internals of Server: its state (Server.cpp: accepting, stopping) and
// one accepted peer's session (ServerSession.cpp: the hello, reads, queued
// writes and the close; ServerSessionTimers.cpp: its timeouts and
// heartbeat). Included by those three files only.
#pragma once

#include "core/net/Asio.h"

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/net/Handshake.h"
#include "core/net/Server.h"
#include "core/net/Stream.h"

namespace aura::net {

class SessionImpl;

// "1500 ms": how the session's messages name a limit.
inline std::string ms(std::chrono::milliseconds t) { return std::to_string(t.count()) + " ms"; }

struct Server::Impl {
  Impl(ServerOptions o, ServerHandlers h) : options(std::move(o)), handlers(std::move(h)) {}

  boost::asio::io_context io;
  boost::asio::ip::tcp::acceptor acceptor{io};
  boost::asio::steady_timer acceptRetry{io};
  std::optional<boost::asio::signal_set> signals;
  ServerOptions options;
  ServerHandlers handlers;
  std::map<std::uint64_t, std::shared_ptr<SessionImpl>> sessions;
  std::uint64_t nextId = 1;
  // Every session reads into this one (Server runs on one thread), so an
  // idle session holds no read buffer.
  std::vector<std::byte> readBuffer = std::vector<std::byte>(64 * 1024);
  bool stopping = false;
  std::string address;
  // Refusals for the session cap are logged once a second at most.
  std::chrono::steady_clock::time_point lastCapLog{};
  std::uint64_t capRefusalsUnlogged = 0;

  void log(const std::string& line) const {
    const std::string text = options.logPrefix + line + "\n";
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
  }
  void startAccept();
  void refuseOverCap(boost::asio::ip::tcp::socket socket);
  void stopNow(bool callHandlers);
};

// States: Tls (its handshake, with ServerOptions::tls), Hello (waiting for
// the peer's Hello), Open, Closing (writing our
// last messages, then lingering), Closed.
class SessionImpl : public Session, public std::enable_shared_from_this<SessionImpl> {
 public:
  SessionImpl(Server::Impl& server, boost::asio::ip::tcp::socket socket, std::uint64_t id);
  void start();
  bool Send(Message message) override;
  void Refuse(const std::string& reason) override;
  void Close() override;
  bool IsOpen() const override { return !closed_.load() && !closing_.load(); }
  std::uint64_t Id() const override { return id_; }
  std::string Peer() const override { return peer_; }
  std::string Describe() const override;
  const Hello& PeerHello() const override { return peerHello_; }
  std::uint64_t BytesSent() const override { return sent_.load(); }
  std::uint64_t BytesReceived() const override { return received_.load(); }

  // Closes at once, without logging; `callHandler` is false when the server
  // is being destroyed.
  void closeNow(const std::string& reason, bool callHandler = true);

 private:
  struct Outgoing {
    std::array<std::byte, kHeaderSize> header;
    Message message;
    std::size_t written = 0;
    bool counted;  // part of queuedBytes_ (user messages are, our own replies not)
    std::size_t size() const { return kHeaderSize + message.payload.size(); }
  };

  // Every completion handler runs inside guard(): no exception leaves an
  // Asio handler; it closes this session only.
  template <class F>
  void guard(F&& f);

  // Logs "<peer>: <why>; closing the session" and closes at once.
  void fail(const std::string& why);
  void armRead(std::chrono::milliseconds after, std::string why) { arm(readTimer_, readGeneration_, after, std::move(why)); }

  void arm(boost::asio::steady_timer& timer, std::uint64_t& generation, std::chrono::milliseconds after, std::string why);
  void disarm(boost::asio::steady_timer& timer, std::uint64_t& generation);
  void onTls(const boost::system::error_code& ec);
  void doRead();
  void onRead(const boost::system::error_code& ec, std::size_t n);
  std::string inProgressText() const;
  bool idleExempt() const;  // of a role that ServerOptions::idleExempt lets stay silent
  // Re-arms the limit on silence (heartbeat sessions, after every read).
  void armSilence();
  // Every timeout / 8: a Heartbeat if nothing went out for timeout / 4.
  void beat();
  // What is left of `limit` since the last message (the hello at first).
  std::chrono::milliseconds sinceMessage(std::chrono::milliseconds limit) const;
  void malformed();
  void hello(const Message& first);
  void deliver(Message m);
  template <class F>
  void callHandler(const std::string& what, F&& f);
  void enqueue(Message m, bool counted);
  void doWrite();
  void onWrite(const boost::system::error_code& ec, std::size_t n);
  void closeAfterFlush(const std::string& reason);

  // Our side is done: send FIN, then drop incoming bytes until the peer
  // closes or kLinger passes (a read is always pending).
  void linger();

  Server::Impl& server_;
  Stream stream_;
  // TLS reads need a buffer per session (an Asio SSL read stays pending);
  // plain ones share the server's. Empty without TLS.
  std::vector<std::byte> tlsBuffer_;
  boost::asio::steady_timer readTimer_;
  boost::asio::steady_timer writeTimer_;
  boost::asio::steady_timer silenceTimer_;
  boost::asio::steady_timer beatTimer_;
  std::uint64_t readGeneration_ = 0;
  std::uint64_t writeGeneration_ = 0;
  std::uint64_t silenceGeneration_ = 0;
  bool heartbeats_ = false;  // of a ServerOptions::heartbeat role
  std::chrono::steady_clock::time_point lastMessage_{};  // the last message but a Heartbeat, or the hello
  std::chrono::steady_clock::time_point lastSend_{};
  Decoder decoder_;
  std::deque<Outgoing> queue_;
  bool writing_ = false;
  bool opened_ = false;
  bool heardSinceHello_ = false;  // a message has arrived after the hello
  std::atomic<bool> closing_{false};
  std::atomic<bool> closed_{false};
  std::atomic<std::size_t> queuedBytes_{0};
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> received_{0};
  std::string closeReason_;
  std::uint64_t id_;
  std::string peer_;
  Hello peerHello_;
  HelloAcceptor helloCheck_;
};

template <class F>
void SessionImpl::guard(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    fail(std::string("internal error: ") + e.what());
  } catch (...) {
    fail("internal error");
  }
}

}  // namespace aura::net
