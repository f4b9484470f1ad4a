// Connection::Impl and the blocking-with-timeout helpers, shared by
// Connection.cpp and Listener.cpp only.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>

#include <poll.h>
#include <sys/socket.h>

#include "core/net/Asio.h"
#include "core/net/Connection.h"
#include "core/net/Stream.h"

#include "core/perf/PerformanceMonitor.h"

namespace aura::net {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Ms = std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

inline constexpr std::size_t kReadChunk = 256 * 1024;

inline std::string ms(Ms t) { return std::to_string(t.count()) + " ms"; }

inline std::string endpointText(const tcp::endpoint& e) { return e.address().to_string() + ":" + std::to_string(e.port()); }

inline Ms remaining(Clock::time_point deadline) {
  return std::max(Ms(0), std::chrono::duration_cast<Ms>(deadline - Clock::now()));
}

// The blocking-with-timeout pattern: start one async operation, run the
// io_context until it completes or `limit` passes; on time-out cancel it and
// run the cancelled handler, so no handler outlives the call. Returns false
// if the operation was cancelled; one that completed just before the cancel
// counts as done (its result is in `ec`).
inline bool runUntilDone(asio::io_context& io, const bool& done, const boost::system::error_code& ec, Ms limit,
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

struct Connection::Impl {
  Impl(Ms timeout, std::size_t maxPayload, TlsPtr tls)
      : stream(io, std::move(tls)), timeout(timeout), maxPayload(maxPayload) {}

  asio::io_context io;
  Stream stream;
  Decoder decoder{kMaxHandshakeBytes};
  std::vector<std::byte> buffer = std::vector<std::byte>(kReadChunk);
  std::string peer;
  Hello peerHello;
  Ms timeout;
  std::size_t maxPayload;
  std::atomic<std::uint64_t> sent = 0;  // the heartbeat thread counts its bytes too
  std::uint64_t received = 0;
  std::atomic<PerformanceMonitor*> monitor = nullptr;
  // The writes (send, sendNow, closeSocket) hold it, so the heartbeat thread
  // writes only between whole messages and never to a closed socket; `open`
  // and `lastSend` change under it.
  std::recursive_mutex writeMutex;
  bool open = false;
  int fd = -1;
  Clock::time_point lastSend = Clock::now();
  Ms silence{0};           // StartHeartbeat's; 0: no heartbeat
  std::jthread heartbeat;  // last, so it stops before the rest goes

  void countSent(std::size_t n) {
    sent += n;
    if (PerformanceMonitor* m = monitor.load()) m->AddBytesSent(n);
  }

  std::string describe() const { return peerHello.name.empty() ? peer : peer + " (" + peerHello.name + ")"; }

  void cancel() {
    boost::system::error_code ignored;
    stream.Socket().cancel(ignored);
  }

  void closeSocket() {
    const std::lock_guard lock(writeMutex);
    boost::system::error_code ignored;
    stream.Socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream.Socket().close(ignored);
    open = false;
  }

  void ensureOpen() const {
    if (!open) throw NetError(describe() + ": connection is closed");
  }

  // A short message written only if the socket takes it at once: used on the
  // way out (Bye, Error, Refuse), where waiting would only delay the close.
  void sendNow(const Message& m) {
    const std::lock_guard lock(writeMutex);
    const auto bytes = Encode(m);
    boost::system::error_code ec;
    stream.Socket().non_blocking(true, ec);
    if (ec) return;
    const std::size_t n = stream.WriteNow(asio::buffer(bytes), ec);
    countSent(n);
    stream.Socket().non_blocking(false, ec);
  }

  void send(const Message& m) {
    const std::lock_guard lock(writeMutex);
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
      stream.AsyncWriteSome(bufs, [&](const boost::system::error_code& e, std::size_t bytes) {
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
      if (n > 0) lastSend = Clock::now();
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
    stream.AsyncReadSome(asio::buffer(buffer), [&](const boost::system::error_code& e, std::size_t bytes) {
      ec = e;
      n = bytes;
      finished = true;
    });
    if (!runUntilDone(io, finished, ec, limit, [this] { cancel(); })) return false;
    received += n;
    if (PerformanceMonitor* m = monitor.load()) m->AddBytesReceived(n);
    if (n > 0) decoder.Feed(std::span(buffer.data(), n));
    if (ec && n == 0) {
      const std::string what = inProgressText();
      closeSocket();
      if (IsClosed(ec)) {
        if (!what.empty()) throw NetError(describe() + ": connection closed in the middle of " + what);
        throw NetError(describe() + ": connection closed by the peer");
      }
      throw NetError(describe() + ": receive failed: " + TlsFailureText(ec) +
                     (what.empty() ? "" : " in the middle of " + what));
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

  // Waits up to `firstWait` for a message other than a Heartbeat to start,
  // then up to `timeout` for each further read of it. Nothing if no message
  // started in time. With heartbeats, no byte at all for `silence` fails.
  std::optional<Message> receive(Ms firstWait) {
    ensureOpen();
    const auto deadline = Clock::now() + firstWait;
    auto heard = Clock::now();  // what came before is read by now
    for (;;) {
      if (auto m = next(MessageType::Error)) {
        if (m->type == MessageType::Heartbeat) continue;  // it only says the peer is alive
        return checked(std::move(*m));
      }
      if (decoder.InProgress()) {
        if (readOnce(timeout)) {
          heard = Clock::now();
          continue;
        }
        const std::string what = inProgressText();
        closeSocket();
        throw NetError(describe() + ": receive timed out after " + ms(timeout) + " in the middle of " + what);
      }
      const Ms left = remaining(deadline);
      const Ms quiet = silence.count() > 0 ? remaining(heard + silence) : Ms::max();
      const bool silenceFirst = quiet <= left;  // also when both end together: silence says more
      if (readOnce(silenceFirst ? quiet : left)) {
        heard = Clock::now();
        continue;
      }
      if (!silenceFirst) return std::nullopt;
      closeSocket();
      throw NetError(describe() + ": silent for " + ms(silence));
    }
  }

  // On the heartbeat thread: one Heartbeat if nothing went out for silence/4
  // and no send is under way (its bytes say as much).
  void beatIfQuiet() {
    const std::unique_lock lock(writeMutex, std::try_to_lock);
    if (!lock || !open || Clock::now() - lastSend < silence / 4) return;
    const auto bytes = Encode(Message{MessageType::Heartbeat, 0, {}});
    const auto deadline = Clock::now() + silence;
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_DONTWAIT | MSG_NOSIGNAL);
      if (n > 0) {
        done += std::size_t(n);
        countSent(std::size_t(n));
        continue;
      }
      pollfd p{fd, POLLOUT, 0};
      const int left = int(remaining(deadline).count());
      if (n < 0 && (errno == EAGAIN || errno == EINTR) && left > 0 && ::poll(&p, 1, left) >= 0) continue;
      // Half a heartbeat would corrupt the stream: end it, so that the
      // owner's next call fails on the closed connection.
      ::shutdown(fd, SHUT_RDWR);
      return;
    }
    lastSend = Clock::now();
  }

  void startHeartbeat(Ms limit) {
    silence = limit;
    const Ms period = std::max(Ms(1), limit / 8);
    heartbeat = std::jthread([this, period](std::stop_token stop) {
      std::mutex m;
      std::condition_variable_any wake;
      std::unique_lock lock(m);
      while (!wake.wait_for(lock, stop, period, [&] { return stop.stop_requested(); })) beatIfQuiet();
    });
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
    fd = stream.Socket().native_handle();
    boost::system::error_code ec;
    stream.Socket().set_option(tcp::no_delay(true), ec);  // small messages (FrameDone, Events) must not wait for Nagle
    const auto remote = stream.Socket().remote_endpoint(ec);
    if (!ec) peer = endpointText(remote);
  }
};

}  // namespace aura::net
