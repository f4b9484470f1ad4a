#include "core/net/Connection.h"

#include "core/net/Asio.h"

#include <algorithm>
#include <array>
#include <functional>

#include "core/perf/PerformanceMonitor.h"

namespace aura::net {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Ms = std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kReadChunk = 256 * 1024;

std::string ms(Ms t) { return std::to_string(t.count()) + " ms"; }

std::string endpointText(const tcp::endpoint& e) { return e.address().to_string() + ":" + std::to_string(e.port()); }

Ms remaining(Clock::time_point deadline) {
  return std::max(Ms(0), std::chrono::duration_cast<Ms>(deadline - Clock::now()));
}

// The blocking-with-timeout pattern: start one async operation, run the
// io_context until it completes or `limit` passes; on time-out cancel it and
// run the cancelled handler, so no handler outlives the call. Returns false
// if the operation was cancelled; one that completed just before the cancel
// counts as done (its result is in `ec`).
bool runUntilDone(asio::io_context& io, const bool& done, const boost::system::error_code& ec, Ms limit,
                  const std::function<void()>& cancel) {
  io.restart();
  io.poll();
  if (!done && limit.count() > 0) {
    io.restart();
    io.run_for(limit);
  }
  if (done) return true;
  cancel();
  io.restart();
  io.run();
  return ec != asio::error::operation_aborted;
}

}  // namespace

struct Connection::Impl {
  Impl(Ms timeout, std::size_t maxPayload) : timeout(timeout), maxPayload(maxPayload) {}

  asio::io_context io;
  tcp::socket socket{io};
  Decoder decoder{kMaxHandshakeBytes};
  std::vector<std::byte> buffer = std::vector<std::byte>(kReadChunk);
  std::string peer;
  Hello peerHello;
  Ms timeout;
  std::size_t maxPayload;
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  PerformanceMonitor* monitor = nullptr;
  bool open = false;

  void countSent(std::size_t n) {
    sent += n;
    if (monitor) monitor->AddBytesSent(n);
  }

  std::string describe() const { return peerHello.name.empty() ? peer : peer + " (" + peerHello.name + ")"; }

  void cancel() {
    boost::system::error_code ignored;
    socket.cancel(ignored);
  }

  void closeSocket() {
    boost::system::error_code ignored;
    socket.shutdown(tcp::socket::shutdown_both, ignored);
    socket.close(ignored);
    open = false;
  }

  void ensureOpen() const {
    if (!open) throw NetError(describe() + ": connection is closed");
  }

  // A short message written only if the socket takes it at once: used on the
  // way out (Bye, Error, Refuse), where waiting would only delay the close.
  void sendNow(const Message& m) {
    const auto bytes = Encode(m);
    boost::system::error_code ec;
    socket.non_blocking(true, ec);
    if (ec) return;
    const std::size_t n = socket.write_some(asio::buffer(bytes), ec);
    countSent(n);
    socket.non_blocking(false, ec);
  }

  void send(const Message& m) {
    ensureOpen();
    const auto header = EncodeHeader(m);
    const std::size_t total = kHeaderSize + m.payload.size();
    std::size_t done = 0;
    while (done < total) {
      std::array<asio::const_buffer, 2> bufs;
      if (done < kHeaderSize) {
        bufs = {asio::buffer(header.data() + done, kHeaderSize - done), asio::buffer(m.payload)};
      } else {
        bufs = {asio::buffer(m.payload.data() + (done - kHeaderSize), total - done), asio::const_buffer()};
      }
      bool finished = false;
      boost::system::error_code ec;
      std::size_t n = 0;
      socket.async_write_some(bufs, [&](const boost::system::error_code& e, std::size_t bytes) {
        ec = e;
        n = bytes;
        finished = true;
      });
      // The limit is on progress, not on the whole message: a large scene on
      // a slow link may take longer than the timeout, a stalled peer may not.
      if (!runUntilDone(io, finished, ec, timeout, [this] { cancel(); })) {
        closeSocket();
        throw NetError(describe() + ": send of a " + TypeName(m.type) + " message timed out after " + ms(timeout) +
                       " (" + std::to_string(done) + " of " + std::to_string(total) + " bytes sent)");
      }
      countSent(n);
      done += n;
      if (ec) {
        closeSocket();
        throw NetError(describe() + ": send of a " + TypeName(m.type) + " message failed: " + ec.message());
      }
    }
  }

  // One read. False if nothing arrived within `limit`; throws if the peer
  // closed or the read failed.
  bool readOnce(Ms limit) {
    bool finished = false;
    boost::system::error_code ec;
    std::size_t n = 0;
    socket.async_read_some(asio::buffer(buffer), [&](const boost::system::error_code& e, std::size_t bytes) {
      ec = e;
      n = bytes;
      finished = true;
    });
    if (!runUntilDone(io, finished, ec, limit, [this] { cancel(); })) return false;
    received += n;
    if (monitor) monitor->AddBytesReceived(n);
    if (n > 0) decoder.Feed(std::span(buffer.data(), n));
    if (ec && n == 0) {
      const std::string what = inProgressText();
      closeSocket();
      if (ec == asio::error::eof) {
        if (!what.empty()) throw NetError(describe() + ": connection closed in the middle of " + what);
        throw NetError(describe() + ": connection closed by the peer");
      }
      throw NetError(describe() + ": receive failed: " + ec.message() + (what.empty() ? "" : " in the middle of " + what));
    }
    return true;
  }

  // "a SceneUpdate message (30 of 124 bytes received)", or "" between messages.
  std::string inProgressText() const {
    if (!decoder.InProgress()) return "";
    const std::string type = decoder.PartialTypeName();
    const std::string what = type.empty() ? "a message header" : "a " + type + " message";
    const std::size_t total = decoder.PartialTotal();
    return what + " (" + std::to_string(decoder.PartialBytes()) + " of " +
           std::to_string(total ? total : kHeaderSize) + (total ? "" : " header") + " bytes received)";
  }

  // The next complete message if the decoder has one; throws if malformed.
  std::optional<Message> next(MessageType replyOnMalformed) {
    Message m;
    switch (decoder.Next(m)) {
      case DecodeStatus::Complete:
        return m;
      case DecodeStatus::NeedMore:
        return std::nullopt;
      case DecodeStatus::Malformed:
        break;
    }
    const std::string type = decoder.PartialTypeName();
    const std::string what = "malformed " + (type.empty() ? "" : type + " ") + "message: " + decoder.Error();
    sendNow(PackText(replyOnMalformed, what));
    closeSocket();
    throw NetError(describe() + ": " + what);
  }

  // Refuse and Error end the connection: they become a NetError.
  Message checked(Message m) {
    if (m.type != MessageType::Refuse && m.type != MessageType::Error) return m;
    std::string text;
    try {
      text = UnpackText(m);
    } catch (const DecodeError& e) {
      text = std::string("(unreadable reason: ") + e.what() + ")";
    }
    closeSocket();
    if (m.type == MessageType::Refuse) throw NetError(describe() + " refused us: " + text);
    throw NetError(describe() + " reported an error: " + text);
  }

  // Waits up to `firstWait` for a message to start, then up to `timeout`
  // for each further read of it. Nothing if no message started in time.
  std::optional<Message> receive(Ms firstWait) {
    ensureOpen();
    for (;;) {
      if (auto m = next(MessageType::Error)) return checked(std::move(*m));
      const bool started = decoder.InProgress();
      const Ms limit = started ? timeout : firstWait;
      if (readOnce(limit)) continue;
      if (!started) return std::nullopt;
      const std::string what = inProgressText();
      closeSocket();
      throw NetError(describe() + ": receive timed out after " + ms(timeout) + " in the middle of " + what);
    }
  }

  // The first message of a connection, all of it before `deadline`, so a
  // peer that trickles its hello cannot hold us. Nothing on time-out.
  std::optional<Message> receiveHandshake(Clock::time_point deadline, MessageType replyOnMalformed) {
    for (;;) {
      if (auto m = next(replyOnMalformed)) return m;
      const Ms left = remaining(deadline);
      if (left.count() == 0 || !readOnce(left)) return std::nullopt;
    }
  }

  void start() {
    open = true;
    boost::system::error_code ec;
    socket.set_option(tcp::no_delay(true), ec);  // small messages (FrameDone, Events) must not wait for Nagle
    const auto remote = socket.remote_endpoint(ec);
    if (!ec) peer = endpointText(remote);
  }
};

Connection::Connection(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Connection::~Connection() { Close(); }

std::unique_ptr<Connection> Connection::Connect(const std::string& host, std::uint16_t port, const Hello& self,
                                                std::chrono::milliseconds timeout, std::size_t maxPayload) {
  auto impl = std::make_unique<Impl>(timeout, maxPayload);
  const std::string target = host + ":" + std::to_string(port);
  const std::string prefix = "connect to " + target + ": ";
  const auto deadline = Clock::now() + timeout;
  impl->peer = target;

  tcp::resolver resolver(impl->io);
  tcp::resolver::results_type endpoints;
  boost::system::error_code ec;
  bool done = false;
  resolver.async_resolve(host, std::to_string(port), [&](const boost::system::error_code& e, auto results) {
    ec = e;
    endpoints = std::move(results);
    done = true;
  });
  if (!runUntilDone(impl->io, done, ec, remaining(deadline), [&] { resolver.cancel(); }))
    throw NetError(prefix + "timed out after " + ms(timeout));
  if (ec) throw NetError(prefix + "cannot resolve " + host + ": " + ec.message());

  done = false;
  asio::async_connect(impl->socket, endpoints, [&](const boost::system::error_code& e, const tcp::endpoint&) {
    ec = e;
    done = true;
  });
  Impl& c = *impl;
  if (!runUntilDone(impl->io, done, ec, remaining(deadline), [&c] {
        boost::system::error_code ignored;
        c.socket.close(ignored);
      }))
    throw NetError(prefix + "timed out after " + ms(timeout));
  if (ec) throw NetError(prefix + ec.message());
  impl->start();

  // The hello shares the connect deadline.
  impl->timeout = std::max(Ms(1), remaining(deadline));
  try {
    impl->send(Pack(self));
  } catch (const NetError& e) {
    throw NetError(prefix + "sending the Hello: " + e.what());
  }
  auto first = impl->receiveHandshake(deadline, MessageType::Error);
  if (!first) {
    impl->closeSocket();
    throw NetError(prefix + "timed out after " + ms(timeout) + " waiting for the Welcome");
  }
  impl->checked(*first);  // a Refuse throws "<peer> refused us: <reason>"
  try {
    const Welcome w = Unpack<Welcome>(*first);
    impl->peerHello = Hello{w.version, w.role, "", w.name};
  } catch (const DecodeError& e) {
    impl->closeSocket();
    throw NetError(prefix + "bad answer to the Hello: " + e.what());
  }
  impl->timeout = timeout;
  impl->decoder.SetMaxPayload(maxPayload);
  return std::unique_ptr<Connection>(new Connection(std::move(impl)));
}

void Connection::Send(const Message& message) { impl_->send(message); }

Message Connection::Receive() {
  auto m = impl_->receive(impl_->timeout);
  if (!m) throw NetError(impl_->describe() + ": receive timed out after " + ms(impl_->timeout));
  return std::move(*m);
}

std::optional<Message> Connection::Poll(std::chrono::milliseconds wait) { return impl_->receive(wait); }

void Connection::Close() {
  if (!impl_ || !impl_->open) return;
  impl_->sendNow(Message{MessageType::Bye, 0, {}});
  impl_->closeSocket();
}

bool Connection::IsOpen() const { return impl_->open; }
std::string Connection::Peer() const { return impl_->peer; }
std::string Connection::Describe() const { return impl_->describe(); }
const Hello& Connection::PeerHello() const { return impl_->peerHello; }
std::uint64_t Connection::BytesSent() const { return impl_->sent; }
std::uint64_t Connection::BytesReceived() const { return impl_->received; }
void Connection::SetMonitor(PerformanceMonitor* monitor) { impl_->monitor = monitor; }
std::chrono::milliseconds Connection::Timeout() const { return impl_->timeout; }
void Connection::SetTimeout(std::chrono::milliseconds timeout) { impl_->timeout = timeout; }

struct Listener::Impl {
  asio::io_context io;
  tcp::acceptor acceptor{io};
  Hello self;
  std::vector<Role> accepts;
  Ms timeout;
  std::size_t maxPayload;
  std::string address;
};

Listener::Listener(const std::string& address, std::uint16_t port, Hello self, std::vector<Role> accepts,
                   std::chrono::milliseconds timeout, std::size_t maxPayload)
    : impl_(std::make_unique<Impl>()) {
  impl_->self = std::move(self);
  impl_->accepts = std::move(accepts);
  impl_->timeout = timeout;
  impl_->maxPayload = maxPayload;
  impl_->address = OpenAcceptor(impl_->acceptor, address, port);
}

Listener::~Listener() = default;

std::uint16_t Listener::Port() const { return impl_->acceptor.local_endpoint().port(); }
std::string Listener::Address() const { return impl_->address; }

std::unique_ptr<Connection> Listener::Accept(std::chrono::milliseconds timeout) {
  auto conn = std::make_unique<Connection::Impl>(impl_->timeout, impl_->maxPayload);
  bool done = false;
  boost::system::error_code ec;
  impl_->acceptor.async_accept(conn->socket, [&](const boost::system::error_code& e) {
    ec = e;
    done = true;
  });
  if (!runUntilDone(impl_->io, done, ec, timeout, [this] {
        boost::system::error_code ignored;
        impl_->acceptor.cancel(ignored);
      }))
    throw NetError("accept on " + impl_->address + ": timed out after " + ms(timeout));
  if (ec) throw NetError("accept on " + impl_->address + ": " + ec.message());
  conn->start();

  // Nothing but the Hello is read before the token and the role are checked.
  std::optional<Message> first;
  try {
    first = conn->receiveHandshake(Clock::now() + impl_->timeout, MessageType::Refuse);
  } catch (const NetError& e) {
    throw NetError(std::string("refused ") + e.what());
  }
  if (!first) {
    conn->closeSocket();
    throw NetError("refused " + conn->peer + ": no Hello within " + ms(impl_->timeout));
  }
  Hello peer;
  if (const auto reason = CheckHello(*first, impl_->self.token, impl_->accepts, peer)) {
    conn->sendNow(PackText(MessageType::Refuse, *reason));
    conn->closeSocket();
    conn->peerHello = peer;
    throw NetError("refused " + conn->describe() + ": " + *reason);
  }
  conn->peerHello = std::move(peer);
  conn->send(Pack(Welcome{kProtocolVersion, impl_->self.role, impl_->self.name}));
  conn->decoder.SetMaxPayload(impl_->maxPayload);
  return std::unique_ptr<Connection>(new Connection(std::move(conn)));
}

}  // namespace aura::net
