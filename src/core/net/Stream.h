// One TCP connection, plain or TLS (<Server tls>): the one place that
// chooses, so that Connection, Listener and Server each keep a single code
// path. Internal to net/'s .cpp files (it includes Asio).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "core/net/Asio.h"
#include "core/net/TlsContext.h"

#include <boost/asio/ssl.hpp>
#include <openssl/ssl.h>

namespace aura::net {

// An ended connection, as plain TCP (eof) and TLS without a close_notify
// (the peers never send one: they close the socket) report it.
inline bool IsClosed(const boost::system::error_code& ec) {
  return ec == boost::asio::error::eof || ec == boost::asio::ssl::error::stream_truncated;
}

// Why a TLS handshake or read failed, with the likely cause where OpenSSL's
// reason is obscure.
inline std::string TlsFailureText(const boost::system::error_code& ec) {
  if (IsClosed(ec)) return "the peer closed the connection";
  if (ec.category() != boost::asio::error::get_ssl_category()) return ec.message();
  switch (ERR_GET_REASON(static_cast<unsigned long>(ec.value()))) {
    case SSL_R_WRONG_VERSION_NUMBER:
    case SSL_R_PACKET_LENGTH_TOO_LONG:
    case SSL_R_HTTP_REQUEST:
    case SSL_R_UNKNOWN_PROTOCOL:
      return ec.message() + " (the peer does not speak TLS: Server.tls=\"off\" there?)";
    default:
      return ec.message();
  }
}

class Stream {
 public:
  Stream(boost::asio::io_context& io, TlsPtr tls) : socket_(io), tls_(std::move(tls)) { wrap(); }
  Stream(boost::asio::ip::tcp::socket socket, TlsPtr tls) : socket_(std::move(socket)), tls_(std::move(tls)) { wrap(); }
  Stream(const Stream&) = delete;  // ssl_ refers to socket_
  Stream& operator=(const Stream&) = delete;

  boost::asio::ip::tcp::socket& Socket() { return socket_; }
  // TLS on and the peer speaks it (AsyncAccept may find it does not).
  bool Secure() const { return ssl_.has_value(); }
  // Whether Heartbeats may flow on this link; both ends ask this one
  // question, so that one never waits for beats the other will not send.
  // Not over TLS yet: Connection's beating thread writes to the socket
  // itself, which would break a TLS record stream.
  bool CarriesHeartbeats() const { return !Secure(); }

  template <class Buffers, class Handler>
  void AsyncReadSome(const Buffers& buffers, Handler&& handler) {
    if (ssl_)
      ssl_->async_read_some(buffers, std::forward<Handler>(handler));
    else
      socket_.async_read_some(buffers, std::forward<Handler>(handler));
  }

  template <class Buffers, class Handler>
  void AsyncWriteSome(const Buffers& buffers, Handler&& handler) {
    if (ssl_)
      ssl_->async_write_some(buffers, std::forward<Handler>(handler));
    else
      socket_.async_write_some(buffers, std::forward<Handler>(handler));
  }

  // One write that takes what the socket accepts at once (the socket must be
  // non-blocking for it): the last words before a close.
  template <class Buffers>
  std::size_t WriteNow(const Buffers& buffers, boost::system::error_code& ec) {
    return ssl_ ? ssl_->write_some(buffers, ec) : socket_.write_some(buffers, ec);
  }

  // The connecting side's handshake; nothing to do without TLS.
  template <class Handler>
  void AsyncConnect(Handler&& handler) {
    ssl_->async_handshake(boost::asio::ssl::stream_base::client, std::forward<Handler>(handler));
  }

  // The accepting side's handshake. It first peeks at the peer's first byte:
  // a TLS handshake record starts the handshake; anything else is a peer
  // without TLS, and the stream becomes plain (Secure() false, no error) so
  // that the caller can refuse it in words it reads.
  template <class Handler>
  void AsyncAccept(Handler handler) {
    using boost::asio::ip::tcp;
    socket_.async_wait(tcp::socket::wait_read, [this, handler = std::move(handler)](
                                                     const boost::system::error_code& ec) mutable {
      if (ec) return handler(ec);
      std::uint8_t first = 0;
      boost::system::error_code peek;
      const std::size_t n = socket_.receive(boost::asio::buffer(&first, 1), tcp::socket::message_peek, peek);
      if (peek == boost::asio::error::would_block) return AsyncAccept(std::move(handler));
      if (peek) return handler(peek);
      if (n == 0) return handler(boost::system::error_code(boost::asio::error::eof));
      if (first != kTlsHandshakeRecord) {
        ssl_.reset();
        return handler(boost::system::error_code());
      }
      ssl_->async_handshake(boost::asio::ssl::stream_base::server, std::move(handler));
    });
  }

 private:
  static constexpr std::uint8_t kTlsHandshakeRecord = 0x16;

  void wrap() {
    if (tls_) ssl_.emplace(socket_, tls_->Native());
  }

  boost::asio::ip::tcp::socket socket_;
  TlsPtr tls_;
  std::optional<boost::asio::ssl::stream<boost::asio::ip::tcp::socket&>> ssl_;
};

}  // namespace aura::net
