// Listener: accepts peers and runs their hellos side by side, so a peer that
// connects and says nothing delays no one: it only holds a place among the
// waiting until its own hello timeout.
#include <poll.h>

#include "core/net/Connection.h"
#include "core/net/ConnectionImpl.h"
#include "core/net/Handshake.h"

namespace aura::net {
namespace {

// Accepted peers whose hello is not complete yet; beyond this the oldest is
// closed, so a flood of silent connections cannot exhaust descriptors.
constexpr std::size_t kMaxWaiting = 64;

}  // namespace

struct Listener::Impl {
  struct Waiting {
    std::unique_ptr<Connection::Impl> conn;
    Clock::time_point deadline;  // of its TLS handshake and hello
    HelloAcceptor hello;
    // With TLS: set once the handshake ended (its error, if any); null once
    // that result was used.
    std::shared_ptr<std::optional<boost::system::error_code>> handshake;
  };

  asio::io_context io;
  tcp::acceptor acceptor{io};
  Hello self;
  std::vector<Role> accepts;
  Ms timeout;
  std::size_t maxPayload;
  TlsPtr tls;
  std::string address;
  std::vector<Waiting> waiting;  // oldest first; kept from one Accept() to the next

  // Takes every connection the backlog holds, without waiting. False if
  // accepting failed (e.g. out of descriptors) rather than ran dry.
  bool acceptQueued() {
    for (;;) {
      auto conn = std::make_unique<Connection::Impl>(timeout, maxPayload, tls);
      boost::system::error_code ec;
      acceptor.accept(conn->stream.Socket(), ec);
      if (ec) return ec == asio::error::would_block || ec == asio::error::try_again;
      conn->start();
      if (waiting.size() >= kMaxWaiting) {
        waiting.front().conn->closeSocket();
        waiting.erase(waiting.begin());
      }
      std::shared_ptr<std::optional<boost::system::error_code>> handshake;
      if (conn->stream.Secure()) {
        handshake = std::make_shared<std::optional<boost::system::error_code>>();
        // Runs on conn->io, advanced by progress().
        conn->stream.AsyncAccept([handshake](const boost::system::error_code& e) { *handshake = e; });
      }
      waiting.push_back({std::move(conn), Clock::now() + timeout, HelloAcceptor(self, accepts), std::move(handshake)});
    }
  }

  // True once waiting[i] has proven the token (its Welcome sent), after
  // reading what arrived and answering it; throws the refusal (and forgets
  // it) if it is malformed, refused, closed or late.
  bool progress(std::size_t i) {
    Connection::Impl& conn = *waiting[i].conn;
    try {
      bool readYet = false;
      if (secured(waiting[i])) {
        for (;;) {
          // Nothing but the hello is read before the token and the role are checked.
          std::optional<Message> m = conn.next(MessageType::Refuse);
          if (!m && !readYet) {
            readYet = true;
            if (conn.readOnce(Ms(0))) continue;
          }
          if (!m) break;
          HelloAcceptor::Step step = waiting[i].hello.Next(*m);
          conn.peerHello = waiting[i].hello.Peer();
          if (step.refusal) {
            conn.sendNow(PackText(MessageType::Refuse, *step.refusal));
            conn.closeSocket();
            throw NetError(conn.describe() + ": " + *step.refusal);
          }
          conn.send(*step.reply);
          if (step.done) return true;
        }
      }
    } catch (const NetError& e) {
      waiting.erase(waiting.begin() + std::ptrdiff_t(i));
      throw NetError(std::string("refused ") + e.what());
    }
    return late(i);
  }

  // True once the TLS handshake (if any) is done; throws if it failed. A
  // peer without TLS gets a plain Refuse, after its first bytes are read so
  // that the close is not a reset that destroys the Refuse.
  bool secured(Waiting& w) {
    if (!w.handshake) return true;
    Connection::Impl& conn = *w.conn;
    conn.io.restart();
    conn.io.poll();
    if (!w.handshake->has_value()) return false;
    const boost::system::error_code ec = **w.handshake;
    w.handshake.reset();
    if (ec) {
      conn.closeSocket();
      throw NetError(conn.peer + ": TLS handshake failed: " + TlsFailureText(ec));
    }
    if (conn.stream.Secure()) return true;
    conn.readOnce(Ms(0));
    conn.sendNow(PackText(MessageType::Refuse, kTlsRequired));
    conn.closeSocket();
    throw NetError(conn.peer + ": " + kTlsRequired);
  }

  // False while waiting[i]'s hello may still complete; throws (and forgets
  // it) once its deadline passed.
  bool late(std::size_t i) {
    Connection::Impl& conn = *waiting[i].conn;
    if (Clock::now() < waiting[i].deadline) return false;
    const std::string peer = conn.peer;
    conn.closeSocket();
    waiting.erase(waiting.begin() + std::ptrdiff_t(i));
    throw NetError("refused " + peer + ": no Hello within " + ms(timeout));
  }

  // Blocks until the acceptor or a waiting peer is readable, `until` or the
  // first hello deadline. After a failed accept the acceptor stays readable:
  // it is left out and retried in 100 ms, so the wait does not spin.
  void wait(Clock::time_point until, bool acceptFailed) {
    std::vector<pollfd> fds;
    if (acceptFailed)
      until = std::min(until, Clock::now() + Ms(100));
    else
      fds.push_back({acceptor.native_handle(), POLLIN, 0});
    for (const Waiting& w : waiting) {
      fds.push_back({w.conn->stream.Socket().native_handle(), POLLIN, 0});
      until = std::min(until, w.deadline);
    }
    const auto left = std::chrono::ceil<Ms>(until - Clock::now()).count();
    if (left > 0) ::poll(fds.data(), fds.size(), int(std::min<long long>(left, 1 << 30)));
  }
};

Listener::Listener(const std::string& address, std::uint16_t port, Hello self, std::vector<Role> accepts,
                   std::chrono::milliseconds timeout, std::size_t maxPayload, TlsPtr tls)
    : impl_(std::make_unique<Impl>()) {
  impl_->tls = std::move(tls);
  impl_->self = std::move(self);
  impl_->accepts = std::move(accepts);
  impl_->timeout = timeout;
  impl_->maxPayload = maxPayload;
  impl_->address = OpenAcceptor(impl_->acceptor, address, port);
  boost::system::error_code ec;
  impl_->acceptor.non_blocking(true, ec);  // Accept() polls; a failure here shows as a blocking accept
  if (ec) throw NetError("listen on " + impl_->address + ": " + ec.message());
}

Listener::~Listener() = default;

std::uint16_t Listener::Port() const { return impl_->acceptor.local_endpoint().port(); }
std::string Listener::Address() const { return impl_->address; }

std::unique_ptr<Connection> Listener::Accept(std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  for (;;) {
    const bool acceptFailed = !impl_->acceptQueued();
    for (std::size_t i = 0; i < impl_->waiting.size();) {
      if (!impl_->progress(i)) {
        ++i;
        continue;
      }
      std::unique_ptr<Connection::Impl> conn = std::move(impl_->waiting[i].conn);
      impl_->waiting.erase(impl_->waiting.begin() + std::ptrdiff_t(i));
      conn->decoder.SetMaxPayload(impl_->maxPayload);
      return std::unique_ptr<Connection>(new Connection(std::move(conn)));
    }
    if (Clock::now() >= until) throw NetError("accept on " + impl_->address + ": timed out after " + ms(timeout));
    impl_->wait(until, acceptFailed);
  }
}

}  // namespace aura::net
