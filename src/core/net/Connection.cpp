#include "core/net/Connection.h"

#include "core/net/ConnectionImpl.h"
#include "core/net/Handshake.h"
#include "core/net/TcpInfo.h"

namespace aura::net {

Connection::Connection(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Connection::~Connection() { Close(); }

std::unique_ptr<Connection> Connection::Connect(const std::string& host, std::uint16_t port, const Hello& self,
                                                std::chrono::milliseconds timeout, std::size_t maxPayload,
                                                TlsPtr tls) {
  auto impl = std::make_unique<Impl>(timeout, maxPayload, std::move(tls));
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
  asio::async_connect(impl->stream.Socket(), endpoints, [&](const boost::system::error_code& e, const tcp::endpoint&) {
    ec = e;
    done = true;
  });
  Impl& c = *impl;
  if (!runUntilDone(impl->io, done, ec, remaining(deadline), [&c] {
        boost::system::error_code ignored;
        c.stream.Socket().close(ignored);
      }))
    throw NetError(prefix + "timed out after " + ms(timeout));
  if (ec) throw NetError(prefix + ec.message());
  impl->start();
  if (impl->stream.Secure()) {
    done = false;
    impl->stream.AsyncConnect([&](const boost::system::error_code& e) {
      ec = e;
      done = true;
    });
    if (!runUntilDone(impl->io, done, ec, remaining(deadline), [&c] { c.cancel(); })) {
      impl->closeSocket();
      throw NetError(prefix + "timed out after " + ms(timeout) + " in the TLS handshake");
    }
    if (ec) {
      impl->closeSocket();
      throw NetError(prefix + "TLS handshake failed: " + TlsFailureText(ec));
    }
  }

  // The hello shares the connect deadline.
  impl->timeout = std::max(Ms(1), remaining(deadline));
  HelloConnector hello(self);
  // The accepting side's next handshake message; a Refuse throws "<peer> refused us: <reason>".
  const auto answer = [&](const char* waitingFor) {
    auto m = impl->receiveHandshake(deadline, MessageType::Error);
    if (!m) {
      impl->closeSocket();
      throw NetError(prefix + "timed out after " + ms(timeout) + " waiting for the " + waitingFor);
    }
    return impl->checked(std::move(*m));
  };
  try {
    impl->send(hello.HelloMessage());
  } catch (const NetError& e) {
    throw NetError(prefix + "sending the Hello: " + e.what());
  }
  Message proof;
  try {
    proof = hello.Answer(answer("Challenge"));
  } catch (const NetError& e) {
    if (!impl->open) throw;
    // A side without the token gets no proof from us, only the refusal.
    impl->sendNow(PackText(MessageType::Refuse, "wrong session token"));
    impl->closeSocket();
    throw NetError(prefix + e.what());
  }
  impl->peerHello = hello.Peer();
  try {
    impl->send(proof);
  } catch (const NetError& e) {
    throw NetError(prefix + "sending the Proof: " + e.what());
  }
  const Message welcome = answer("Welcome");
  try {
    Unpack<Welcome>(welcome);
  } catch (const DecodeError& e) {
    impl->closeSocket();
    throw NetError(prefix + "bad answer to the Proof: " + e.what());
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
std::optional<double> Connection::DeliveryRate() const {
  if (!impl_->open) return std::nullopt;
  return TcpDeliveryRate(impl_->stream.Socket().native_handle());
}
void Connection::SetMonitor(PerformanceMonitor* monitor) { impl_->monitor = monitor; }
void Connection::StartHeartbeat(std::chrono::milliseconds silence) {
  if (!impl_->stream.CarriesHeartbeats()) return;
  if (!impl_->heartbeat.joinable() && silence.count() > 0) impl_->startHeartbeat(silence);
}
std::chrono::milliseconds Connection::Timeout() const { return impl_->timeout; }
void Connection::SetTimeout(std::chrono::milliseconds timeout) { impl_->timeout = timeout; }

}  // namespace aura::net
