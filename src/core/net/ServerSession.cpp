#include "core/net/ServerSession.h"

#include <algorithm>
#include <cstdio>

#include "core/perf/PerformanceMonitor.h"

namespace aura::net {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Ms = std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

// After our last message (a Refuse or an Error) we read and drop what the
// peer still sends, so the close is a FIN and not a reset that could destroy
// that message before the peer reads it; this long at most.
constexpr Ms kLinger{1000};

}  // namespace

SessionImpl::SessionImpl(Server::Impl& server, tcp::socket socket, std::uint64_t id)
    : server_(server),
      stream_(std::move(socket), server.options.tls),
      readTimer_(server.io),
      writeTimer_(server.io),
      silenceTimer_(server.io),
      beatTimer_(server.io),
      decoder_(kMaxHandshakeBytes),
      id_(id),
      helloCheck_(server.options.self, server.options.accepts) {}

void SessionImpl::start() {
  boost::system::error_code ec;
  tcp::socket& socket = stream_.Socket();
  socket.set_option(tcp::no_delay(true), ec);
  socket.non_blocking(true, ec);  // doRead's read_some must not block after a spurious wake
  const auto remote = socket.remote_endpoint(ec);
  peer_ = ec ? std::string("unknown peer") : remote.address().to_string() + ":" + std::to_string(remote.port());
  // The whole hello (and the TLS handshake before it) must arrive within the
  // timeout, however it trickles in.
  armRead(server_.options.timeout, "no Hello within " + ms(server_.options.timeout));
  if (!stream_.Secure()) return doRead();
  stream_.AsyncAccept([self = shared_from_this()](const boost::system::error_code& e) {
    self->guard([&] { self->onTls(e); });
  });
}

void SessionImpl::onTls(const boost::system::error_code& ec) {
  if (closed_.load() || ec == asio::error::operation_aborted) return;
  if (ec) {
    server_.log("refused " + peer_ + ": TLS handshake failed: " + TlsFailureText(ec));
    return closeNow("TLS handshake failed");
  }
  if (!stream_.Secure()) {  // a peer without TLS: refused in plain framing
    server_.log("refused " + peer_ + ": " + kTlsRequired);
    enqueue(PackText(MessageType::Refuse, kTlsRequired), false);
    closeAfterFlush(kTlsRequired);
  } else {
    tlsBuffer_.resize(16 * 1024);  // one TLS record's plaintext
  }
  doRead();
}

bool SessionImpl::Send(Message message) {
  const std::size_t size = kHeaderSize + message.payload.size();
  if (closed_.load() || closing_.load()) return false;
  const std::size_t queued = queuedBytes_.fetch_add(size) + size;
  if (queued > server_.options.maxQueuedBytes) {
    queuedBytes_.fetch_sub(size);
    const std::string why = "send queue over its limit (" + std::to_string(queued) + " bytes with a " +
                            TypeName(message.type) + " message, limit " +
                            std::to_string(server_.options.maxQueuedBytes) + ")";
    asio::post(server_.io, [self = shared_from_this(), why] { self->guard([&] { self->fail(why); }); });
    return false;
  }
  asio::post(server_.io, [self = shared_from_this(), m = std::move(message)]() mutable {
    self->guard([&] { self->enqueue(std::move(m), true); });
  });
  return true;
}

void SessionImpl::Refuse(const std::string& reason) {
  asio::post(server_.io, [self = shared_from_this(), reason] {
    self->guard([&] {
      self->enqueue(PackText(MessageType::Refuse, reason), false);
      self->closeAfterFlush("closed by us");
    });
  });
}

void SessionImpl::Close() {
  asio::post(server_.io, [self = shared_from_this()] { self->guard([&] { self->closeAfterFlush("closed by us"); }); });
}

std::string SessionImpl::Describe() const {
  return peerHello_.name.empty() ? peer_ : peer_ + " (" + peerHello_.name + ")";
}

void SessionImpl::closeNow(const std::string& reason, bool callHandler) {
  if (closed_.exchange(true)) return;
  boost::system::error_code ignored;
  readTimer_.cancel();
  writeTimer_.cancel();
  silenceTimer_.cancel();
  beatTimer_.cancel();
  stream_.Socket().shutdown(tcp::socket::shutdown_both, ignored);
  stream_.Socket().close(ignored);
  queue_.clear();
  auto self = shared_from_this();
  server_.sessions.erase(id_);
  if (callHandler && opened_ && server_.handlers.closed) {
    try {
      server_.handlers.closed(self, reason);
    } catch (const std::exception& e) {
      server_.log(Describe() + ": closed handler failed: " + e.what());
    } catch (...) {
      server_.log(Describe() + ": closed handler failed");
    }
  }
}

void SessionImpl::fail(const std::string& why) {
  if (closed_.load()) return;
  server_.log(Describe() + ": " + why + "; closing the session");
  closeNow(why);
}

void SessionImpl::doRead() {
  if (stream_.Secure()) {
    stream_.AsyncReadSome(asio::buffer(tlsBuffer_), [self = shared_from_this()](const boost::system::error_code& ec,
                                                                                std::size_t n) {
      self->guard([&] { self->onRead(ec, n); });
    });
    return;
  }
  // Waits until bytes are there, then reads them into the server's one
  // buffer (the server runs on one thread): a waiting session holds no read
  // buffer of its own, so thousands of idle ones cost little.
  stream_.Socket().async_wait(tcp::socket::wait_read, [self = shared_from_this()](const boost::system::error_code& ec) {
    self->guard([&] {
      if (ec) return self->onRead(ec, 0);
      boost::system::error_code readError;
      std::vector<std::byte>& buffer = self->server_.readBuffer;
      const std::size_t n = self->stream_.Socket().read_some(asio::buffer(buffer), readError);
      if (readError == asio::error::would_block) return self->doRead();
      self->onRead(readError, n);
    });
  });
}

void SessionImpl::onRead(const boost::system::error_code& ec, std::size_t n) {
  if (closed_.load() || ec == asio::error::operation_aborted) return;
  received_ += n;
  if (server_.options.monitor) server_.options.monitor->AddBytesReceived(n);
  if (closing_.load()) {  // lingering: drop what arrives until the peer closes
    if (ec) return closeNow(closeReason_);
    return doRead();
  }
  if (n > 0) decoder_.Feed(std::span(stream_.Secure() ? tlsBuffer_.data() : server_.readBuffer.data(), n));
  if (n > 0 && heartbeats_) armSilence();
  for (;;) {
    Message m;
    const DecodeStatus status = decoder_.Next(m);
    if (status == DecodeStatus::NeedMore) break;
    if (status == DecodeStatus::Malformed) {
      malformed();
      return doRead();  // linger: keep reading until the peer closes
    }
    if (!opened_) {
      hello(m);
    } else if (m.type != MessageType::Heartbeat) {  // a Heartbeat only says the peer is alive
      heardSinceHello_ = true;
      lastMessage_ = Clock::now();
      deliver(std::move(m));
    }
    if (closed_.load() || closing_.load()) {
      if (!closed_.load()) doRead();
      return;
    }
  }
  if (ec) {
    if (decoder_.InProgress()) return fail("connection closed in the middle of " + inProgressText());
    return closeNow(IsClosed(ec) ? "disconnected" : TlsFailureText(ec));
  }
  if (opened_) {
    // Between messages a session may idle; inside one it must keep moving.
    if (decoder_.InProgress())
      armRead(server_.options.timeout, "timed out after " + ms(server_.options.timeout) + " in the middle of " +
                                           inProgressText());
    else if (!heardSinceHello_ && server_.options.firstMessageTimeout.count() > 0)
      armRead(sinceMessage(server_.options.firstMessageTimeout),
              "no message within " + ms(server_.options.firstMessageTimeout) + " after the Hello");
    else if (server_.options.idleTimeout.count() > 0 && !idleExempt())
      armRead(sinceMessage(server_.options.idleTimeout), "idle for " + ms(server_.options.idleTimeout));
    else
      disarm(readTimer_, readGeneration_);
  }
  doRead();
}

bool SessionImpl::idleExempt() const {
  const std::vector<Role>& roles = server_.options.idleExempt;
  return std::find(roles.begin(), roles.end(), peerHello_.role) != roles.end();
}

std::string SessionImpl::inProgressText() const {
  const std::string type = decoder_.PartialTypeName();
  const std::size_t total = decoder_.PartialTotal();
  return (type.empty() ? std::string("a message header") : "a " + type + " message") + " (" +
         std::to_string(decoder_.PartialBytes()) + " of " + std::to_string(total ? total : kHeaderSize) +
         (total ? "" : " header") + " bytes received)";
}

void SessionImpl::malformed() {
  const std::string type = decoder_.PartialTypeName();
  const std::string what = "malformed " + (type.empty() ? "" : type + " ") + "message: " + decoder_.Error();
  server_.log(Describe() + ": " + what + "; closing the session");
  enqueue(PackText(opened_ ? MessageType::Error : MessageType::Refuse, what), false);
  closeAfterFlush(what);
}

void SessionImpl::hello(const Message& m) {
  HelloAcceptor::Step step = helloCheck_.Next(m);
  peerHello_ = helloCheck_.Peer();
  if (step.refusal) {
    server_.log("refused " + Describe() + ": " + *step.refusal);
    enqueue(PackText(MessageType::Refuse, *step.refusal), false);
    return closeAfterFlush(*step.refusal);
  }
  enqueue(std::move(*step.reply), false);  // the Challenge, or the Welcome
  if (!step.done) return;
  opened_ = true;
  lastMessage_ = Clock::now();
  disarm(readTimer_, readGeneration_);
  decoder_.SetMaxPayload(server_.options.maxPayload);
  const std::vector<Role>& beating = server_.options.heartbeat;
  heartbeats_ = stream_.CarriesHeartbeats() && std::find(beating.begin(), beating.end(), peerHello_.role) != beating.end();
  if (heartbeats_) {
    armSilence();
    beat();
  }
  if (server_.handlers.opened) callHandler("opened handler", [&] { server_.handlers.opened(shared_from_this()); });
}

void SessionImpl::deliver(Message m) {
  if (m.type == MessageType::Bye) return closeNow("bye");
  if (m.type == MessageType::Error || m.type == MessageType::Refuse) {
    std::string text;
    try {
      text = UnpackText(m);
    } catch (const DecodeError& e) {
      text = std::string("(unreadable: ") + e.what() + ")";
    }
    return fail("peer reported an error: " + text);
  }
  if (!server_.handlers.message) return;
  const std::string type = TypeName(m.type);
  callHandler(type + " handler", [&] { server_.handlers.message(shared_from_this(), std::move(m)); });
}

template <class F>
void SessionImpl::callHandler(const std::string& what, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    fail(what + " failed: " + e.what());
  } catch (...) {
    fail(what + " failed");
  }
}

void SessionImpl::enqueue(Message m, bool counted) {
  if (closed_.load() || closing_.load()) {
    if (counted) queuedBytes_.fetch_sub(kHeaderSize + m.payload.size());
    return;
  }
  Outgoing out{EncodeHeader(m), std::move(m), 0, counted};
  queue_.push_back(std::move(out));
  if (!writing_) doWrite();
}

void SessionImpl::doWrite() {
  writing_ = true;
  Outgoing& out = queue_.front();
  std::array<asio::const_buffer, 2> bufs;
  if (out.written < kHeaderSize)
    bufs = {asio::buffer(out.header.data() + out.written, kHeaderSize - out.written), asio::buffer(out.message.payload)};
  else
    bufs = {asio::buffer(out.message.payload.data() + (out.written - kHeaderSize), out.size() - out.written),
            asio::const_buffer()};
  // The limit is on progress: a stalled reader is dropped, a slow one is not.
  arm(writeTimer_, writeGeneration_, server_.options.timeout,
      "send of a " + TypeName(out.message.type) + " message timed out after " + ms(server_.options.timeout) + " (" +
          std::to_string(out.written) + " of " + std::to_string(out.size()) + " bytes sent)");
  stream_.AsyncWriteSome(bufs, [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
    self->guard([&] { self->onWrite(ec, n); });
  });
}

void SessionImpl::onWrite(const boost::system::error_code& ec, std::size_t n) {
  if (closed_.load() || ec == asio::error::operation_aborted) return;
  sent_ += n;
  if (n > 0) lastSend_ = Clock::now();
  if (server_.options.monitor) server_.options.monitor->AddBytesSent(n);
  if (ec) {
    writing_ = false;
    if (closing_.load()) return closeNow(closeReason_);
    return fail("send failed: " + ec.message());
  }
  Outgoing& out = queue_.front();
  out.written += n;
  if (out.written == out.size()) {
    if (out.counted) queuedBytes_.fetch_sub(out.size());
    queue_.pop_front();
  }
  if (!queue_.empty()) return doWrite();
  writing_ = false;
  disarm(writeTimer_, writeGeneration_);
  if (closing_.load()) linger();
}

void SessionImpl::closeAfterFlush(const std::string& reason) {
  if (closed_.load() || closing_.load()) return;
  closing_ = true;
  closeReason_ = reason;
  if (!writing_) linger();
}

void SessionImpl::linger() {
  boost::system::error_code ignored;
  stream_.Socket().shutdown(tcp::socket::shutdown_send, ignored);
  armRead(std::min(kLinger, server_.options.timeout), closeReason_);
}

}  // namespace aura::net
