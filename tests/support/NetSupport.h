// Loopback helpers for the net tests: hellos, a peer that speaks raw
// bytes, and an echo Server on its own thread.
#pragma once

#include <array>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it
#include <vector>

#include <boost/asio.hpp>
#include <gtest/gtest.h>

#include "core/net/Handshake.h"
#include "core/net/Message.h"
#include "core/net/Server.h"
#include "support/TestSupport.h"

namespace aura::net::test {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Ms = std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

inline constexpr Ms kTimeout{200};
inline constexpr std::size_t kMax = 1 << 20;

inline const Hello kSlave{kProtocolVersion, Role::Slave, "t0ken", "slave 0"};
inline const Hello kMaster{kProtocolVersion, Role::Master, "t0ken", "master"};

inline std::string local(std::uint16_t port) { return "127.0.0.1:" + std::to_string(port); }

inline std::vector<std::byte> payload(std::size_t n) {
  std::vector<std::byte> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = std::byte(i * 7 + 1);
  return b;
}

using ::aura::test::Since;

// A peer that speaks raw bytes, for the cases a Connection never produces.
struct RawPeer {
  asio::io_context io;
  tcp::socket socket{io};

  explicit RawPeer(std::uint16_t port) { socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port)); }
  void write(const std::vector<std::byte>& b) { asio::write(socket, asio::buffer(b)); }
  Message read() {
    std::array<std::byte, kHeaderSize> h;
    asio::read(socket, asio::buffer(h));
    Decoder d(kMax);
    d.Feed(h);
    std::uint32_t n;
    std::memcpy(&n, h.data() + 8, 4);
    std::vector<std::byte> p(n);
    asio::read(socket, asio::buffer(p));
    d.Feed(p);
    Message m;
    EXPECT_EQ(d.Next(m), DecodeStatus::Complete);
    return m;
  }
  // Reads until the peer closes; false if it did not close within `limit`.
  bool closedWithin(Ms limit) {
    socket.non_blocking(true);
    const auto start = Clock::now();
    std::array<char, 4096> sink;
    while (Since(start) < limit) {
      boost::system::error_code ec;
      socket.read_some(asio::buffer(sink), ec);
      if (ec == asio::error::eof || ec == asio::error::connection_reset) return true;
      if (ec == asio::error::would_block) std::this_thread::sleep_for(Ms(5));
    }
    return false;
  }
  // The whole hello: Hello, the accepting side's Challenge, our Proof, its Welcome.
  void hello(const Hello& h) {
    HelloConnector connector(h);
    write(Encode(connector.HelloMessage()));
    write(Encode(connector.Answer(read())));
    EXPECT_EQ(read().type, MessageType::Welcome);
  }
};

// An echo server on its own thread, with stderr captured for its log lines.
struct EchoServer {
  std::vector<std::string> closed;
  std::mutex mutex;
  Server server;
  std::thread thread;

  explicit EchoServer(ServerOptions o)
      : server(std::move(o), ServerHandlers{
                                 nullptr,
                                 [](const SessionPtr& s, Message m) {
                                   if (m.type == MessageType::Register) throw std::runtime_error("no registrations here");
                                   s->Send(std::move(m));
                                 },
                                 [this](const SessionPtr& s, const std::string& why) {
                                   std::lock_guard lock(mutex);
                                   closed.push_back(s->PeerHello().name + ": " + why);
                                 },
                             }) {
    thread = std::thread([this] { server.Run(); });
  }
  ~EchoServer() {
    server.Stop();
    thread.join();
  }
};

inline ServerOptions echoOptions() {
  ServerOptions o;
  o.self = kSlave;
  o.accepts = {Role::Master};
  o.timeout = kTimeout;
  o.maxPayload = 4096;
  o.logPrefix = "echo: ";
  return o;
}

}  // namespace aura::net::test
