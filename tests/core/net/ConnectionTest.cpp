// Connection and Listener over real loopback sockets, and the Server's
// per-session error handling (the Server has no test file of its own; the
// ARS tests drive it through aura-ars).
#include <gtest/gtest.h>

#include <future>
#include <mutex>
#include <thread>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it

#include <boost/asio.hpp>

#include "core/net/Connection.h"
#include "support/TestSupport.h"
#include "core/net/Server.h"

namespace aura::net {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Ms = std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

constexpr Ms kTimeout{200};
constexpr std::size_t kMax = 1 << 20;

const Hello kSlave{kProtocolVersion, Role::Slave, "t0ken", "slave 0"};
const Hello kMaster{kProtocolVersion, Role::Master, "t0ken", "master"};

std::string local(std::uint16_t port) { return "127.0.0.1:" + std::to_string(port); }

std::vector<std::byte> payload(std::size_t n) {
  std::vector<std::byte> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = std::byte(i * 7 + 1);
  return b;
}

using ::aura::test::NetErrorOf;
using ::aura::test::Since;

// A listener for master peers and a connected master client.
struct Pair {
  Listener listener{"127.0.0.1", 0, kSlave, {Role::Master}, Ms(5000), kMax};
  std::unique_ptr<Connection> server;
  std::unique_ptr<Connection> client;

  explicit Pair(const Hello& clientHello = kMaster, std::size_t clientMax = kMax) {
    auto accepted = std::async(std::launch::async, [&] { return listener.Accept(Ms(5000)); });
    client = Connection::Connect("127.0.0.1", listener.Port(), clientHello, Ms(5000), clientMax);
    server = accepted.get();
  }
};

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
  void hello(const Hello& h) {
    write(Encode(Pack(h)));
    EXPECT_EQ(read().type, MessageType::Welcome);
  }
};

TEST(Connection, helloExchangeGivesEachSideThePeersHello) {
  Pair p;
  EXPECT_EQ(p.client->PeerHello().role, Role::Slave);
  EXPECT_EQ(p.client->PeerHello().name, "slave 0");
  EXPECT_EQ(p.client->PeerHello().token, "");
  EXPECT_EQ(p.server->PeerHello().role, Role::Master);
  EXPECT_EQ(p.server->PeerHello().name, "master");
  EXPECT_EQ(p.server->PeerHello().token, "");
  EXPECT_EQ(p.client->Peer(), local(p.listener.Port()));
  EXPECT_EQ(p.client->Describe(), local(p.listener.Port()) + " (slave 0)");
  EXPECT_EQ(p.listener.Address(), local(p.listener.Port()));

  p.client->Send(Message{MessageType::SceneUpdate, 41, payload(300000)});
  const Message m = p.server->Receive();
  EXPECT_EQ(m.type, MessageType::SceneUpdate);
  EXPECT_EQ(m.frame, 41u);
  EXPECT_EQ(m.payload, payload(300000));
  p.server->Send(Message{MessageType::FrameDone, 41, {}});
  EXPECT_EQ(p.client->Receive().frame, 41u);
}

TEST(Connection, wrongTokenIsRefusedWithTheReason) {
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, kTimeout, kMax);
  auto accepted = std::async(std::launch::async, [&] { return NetErrorOf([&] { listener.Accept(Ms(5000)); }); });
  Hello wrong = kMaster;
  wrong.token = "guess";
  EXPECT_EQ(NetErrorOf([&] { Connection::Connect("127.0.0.1", listener.Port(), wrong, Ms(5000), kMax); }),
            local(listener.Port()) + " refused us: wrong session token");
  const std::string serverSide = accepted.get();
  EXPECT_EQ(serverSide.rfind("refused 127.0.0.1:", 0), 0u) << serverSide;
  EXPECT_TRUE(serverSide.ends_with(" (master): wrong session token")) << serverSide;
}

TEST(Connection, wrongRoleIsRefusedWithTheReason) {
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, kTimeout, kMax);
  auto accepted = std::async(std::launch::async, [&] { return NetErrorOf([&] { listener.Accept(Ms(5000)); }); });
  Hello display{kProtocolVersion, Role::Display, "t0ken", "display"};
  EXPECT_EQ(NetErrorOf([&] { Connection::Connect("127.0.0.1", listener.Port(), display, Ms(5000), kMax); }),
            local(listener.Port()) + " refused us: role display is not accepted here (accepted: master)");
  EXPECT_TRUE(accepted.get().ends_with(" (display): role display is not accepted here (accepted: master)"));
}

TEST(Connection, garbageInsteadOfAHelloIsRefused) {
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, kTimeout, kMax);
  auto accepted = std::async(std::launch::async, [&] { return NetErrorOf([&] { listener.Accept(Ms(5000)); }); });
  RawPeer raw(listener.Port());
  const std::string request = "GET / HTTP/1.1\r\n\r\n";
  std::vector<std::byte> b(request.size());
  std::memcpy(b.data(), request.data(), b.size());
  raw.write(b);
  const std::string reason = "malformed message: bad magic 0x20544547 (expected 0x41525541, \"AURA\")";
  const std::string serverSide = accepted.get();
  EXPECT_TRUE(serverSide.starts_with("refused 127.0.0.1:")) << serverSide;
  EXPECT_TRUE(serverSide.ends_with(": " + reason)) << serverSide;
  const Message refuse = raw.read();
  EXPECT_EQ(refuse.type, MessageType::Refuse);
  EXPECT_EQ(UnpackText(refuse), reason);
}

TEST(Connection, receiveTimesOutWhenThePeerSendsNothing) {
  Pair p;
  p.client->SetTimeout(kTimeout);
  const auto start = Clock::now();
  EXPECT_EQ(NetErrorOf([&] { p.client->Receive(); }),
            local(p.listener.Port()) + " (slave 0): receive timed out after 200 ms");
  EXPECT_GE(Since(start), Ms(190));
  EXPECT_LT(Since(start), Ms(1500));
  // A timeout between messages leaves the connection usable.
  EXPECT_TRUE(p.client->IsOpen());
  p.server->Send(Message{MessageType::SceneUpdate, 5, payload(10)});
  EXPECT_EQ(p.client->Receive().payload, payload(10));
}

TEST(Connection, pollReturnsNothingUntilAMessageStarts) {
  Pair p;
  EXPECT_EQ(p.client->Poll(Ms(0)), std::nullopt);
  const auto start = Clock::now();
  EXPECT_EQ(p.client->Poll(Ms(50)), std::nullopt);
  EXPECT_GE(Since(start), Ms(45));
  p.server->Send(Message{MessageType::SceneUpdate, 6, payload(3)});
  const auto m = p.client->Poll(Ms(2000));
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->frame, 6u);
}

TEST(Connection, peerClosingMidMessageReportsClosed) {
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, kTimeout, kMax);
  auto accepted = std::async(std::launch::async, [&] { return listener.Accept(Ms(5000)); });
  RawPeer raw(listener.Port());
  raw.hello(kMaster);
  auto server = accepted.get();
  auto half = Encode(Message{MessageType::SceneUpdate, 1, payload(100)});
  half.resize(30);
  raw.write(half);
  raw.socket.close();
  EXPECT_EQ(NetErrorOf([&] { server->Receive(); }),
            server->Describe() + ": connection closed in the middle of a SceneUpdate message (30 of 124 bytes received)");
  EXPECT_FALSE(server->IsOpen());
  EXPECT_EQ(NetErrorOf([&] { server->Receive(); }), server->Describe() + ": connection is closed");
}

TEST(Connection, aPeerStallingInsideAMessageTimesOutAndCloses) {
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, kTimeout, kMax);
  auto accepted = std::async(std::launch::async, [&] { return listener.Accept(Ms(5000)); });
  RawPeer raw(listener.Port());
  raw.hello(kMaster);
  auto server = accepted.get();
  auto half = Encode(Message{MessageType::SceneUpdate, 1, payload(100)});
  half.resize(30);
  raw.write(half);
  EXPECT_EQ(NetErrorOf([&] { server->Receive(); }),
            server->Describe() +
                ": receive timed out after 200 ms in the middle of a SceneUpdate message (30 of 124 bytes received)");
  EXPECT_FALSE(server->IsOpen());
}

TEST(Connection, sendTimesOutWhenThePeerStopsReading) {
  Pair p;
  p.client->SetTimeout(kTimeout);
  // Far more than the loopback socket buffers hold.
  const std::string error =
      NetErrorOf([&] { p.client->Send(Message{MessageType::SceneUpdate, 1, std::vector<std::byte>(32 << 20)}); });
  const std::string prefix = local(p.listener.Port()) + " (slave 0): send of a SceneUpdate message timed out after 200 ms (";
  EXPECT_TRUE(error.starts_with(prefix)) << error;
  EXPECT_TRUE(error.ends_with(" of 33554456 bytes sent)")) << error;
  EXPECT_FALSE(p.client->IsOpen());
  EXPECT_GT(p.client->BytesSent(), Encode(Pack(kMaster)).size());
}

TEST(Connection, peerClosingBetweenMessagesReportsClosed) {
  Pair p;
  p.client->Close();
  EXPECT_EQ(p.server->Receive().type, MessageType::Bye);
  EXPECT_EQ(NetErrorOf([&] { p.server->Receive(); }), p.server->Describe() + ": connection closed by the peer");
}

TEST(Connection, oversizedMessageClosesTheConnectionWithTheReason) {
  Pair p(kMaster, 1024);
  p.server->Send(Message{MessageType::SceneUpdate, 9, payload(2000)});
  const std::string reason = "malformed SceneUpdate message: payload of 2000 bytes exceeds the limit of 1024 bytes";
  EXPECT_EQ(NetErrorOf([&] { p.client->Receive(); }), local(p.listener.Port()) + " (slave 0): " + reason);
  EXPECT_FALSE(p.client->IsOpen());
  // The sender learns why before the connection ends.
  EXPECT_EQ(NetErrorOf([&] { p.server->Receive(); }), p.server->Describe() + " reported an error: " + reason);
}

TEST(Connection, byteCountersEqualWhatThePeerReceived) {
  Pair p;
  const std::uint64_t hello = Encode(Pack(kMaster)).size();
  const std::uint64_t welcome = Encode(Pack(Welcome{kProtocolVersion, Role::Slave, "slave 0"})).size();
  EXPECT_EQ(p.client->BytesSent(), hello);
  EXPECT_EQ(p.client->BytesReceived(), welcome);
  for (std::size_t n : {0u, 1u, 5000u, 700000u}) {
    p.client->Send(Message{MessageType::SceneUpdate, n, payload(n)});
    EXPECT_EQ(p.server->Receive().payload.size(), n);
  }
  p.server->Send(Message{MessageType::FrameDone, 1, {}});
  p.client->Receive();
  EXPECT_EQ(p.server->BytesReceived(), p.client->BytesSent());
  EXPECT_EQ(p.client->BytesReceived(), p.server->BytesSent());
  EXPECT_EQ(p.client->BytesSent(), hello + 4 * kHeaderSize + 705001);
  EXPECT_EQ(p.server->BytesSent(), welcome + kHeaderSize);
}

TEST(Connection, connectToAClosedPortNamesThePeer) {
  std::uint16_t port;
  {
    Listener gone("127.0.0.1", 0, kSlave, {Role::Master}, kTimeout, kMax);
    port = gone.Port();
  }
  EXPECT_EQ(NetErrorOf([&] { Connection::Connect("127.0.0.1", port, kMaster, kTimeout, kMax); }),
            "connect to " + local(port) + ": Connection refused");
}

TEST(Connection, connectTimesOutWhenNoWelcomeComes) {
  // The kernel completes the TCP handshake for a listening socket that
  // never accepts, so only the Welcome is missing.
  asio::io_context io;
  tcp::acceptor mute(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  const std::uint16_t port = mute.local_endpoint().port();
  const auto start = Clock::now();
  EXPECT_EQ(NetErrorOf([&] { Connection::Connect("127.0.0.1", port, kMaster, kTimeout, kMax); }),
            "connect to " + local(port) + ": timed out after 200 ms waiting for the Welcome");
  EXPECT_GE(Since(start), Ms(190));
  EXPECT_LT(Since(start), Ms(1500));
}

TEST(Connection, acceptTimesOutWithoutAPeer) {
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, kTimeout, kMax);
  EXPECT_EQ(NetErrorOf([&] { listener.Accept(Ms(50)); }),
            "accept on " + local(listener.Port()) + ": timed out after 50 ms");
}

TEST(Connection, listenerOnATakenPortSaysSo) {
  Listener first("127.0.0.1", 0, kSlave, {Role::Master}, kTimeout, kMax);
  EXPECT_EQ(NetErrorOf([&] { Listener("127.0.0.1", first.Port(), kSlave, {Role::Master}, kTimeout, kMax); }),
            "listen on " + local(first.Port()) + ": Address already in use");
  EXPECT_EQ(NetErrorOf([&] { Listener("localhost", 0, kSlave, {Role::Master}, kTimeout, kMax); }),
            "listen on localhost:0: not an IP address");
}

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

ServerOptions echoOptions() {
  ServerOptions o;
  o.self = kSlave;
  o.accepts = {Role::Master};
  o.timeout = kTimeout;
  o.maxPayload = 4096;
  o.logPrefix = "echo: ";
  return o;
}

TEST(ConnectionServer, dropsAPeerThatSendsNothingAfterTheTimeout) {
  testing::internal::CaptureStderr();
  std::string log;
  {
    EchoServer echo(echoOptions());
    RawPeer silent(echo.server.Port());
    const auto start = Clock::now();
    EXPECT_TRUE(silent.closedWithin(Ms(3000)));
    EXPECT_GE(Since(start), Ms(190));
  }
  log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("echo: 127.0.0.1:"), std::string::npos) << log;
  EXPECT_NE(log.find(": no Hello within 200 ms; closing the session\n"), std::string::npos) << log;
}

TEST(ConnectionServer, dropsHalfAHeaderAfterTheTimeout) {
  testing::internal::CaptureStderr();
  {
    EchoServer echo(echoOptions());
    RawPeer raw(echo.server.Port());
    raw.hello(kMaster);
    auto half = Encode(Message{MessageType::SceneUpdate, 1, payload(10)});
    half.resize(10);
    raw.write(half);
    const auto start = Clock::now();
    EXPECT_TRUE(raw.closedWithin(Ms(3000)));
    EXPECT_GE(Since(start), Ms(190));
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (master): timed out after 200 ms in the middle of a SceneUpdate message "
                     "(10 of 24 header bytes received); closing the session\n"),
            std::string::npos)
      << log;
}

TEST(ConnectionServer, anIdleTimeoutClosesQuietSessions) {
  ServerOptions o = echoOptions();
  o.idleTimeout = Ms(150);
  testing::internal::CaptureStderr();
  {
    EchoServer echo(o);
    auto c = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    c->Send(Message{MessageType::FrameDone, 1, {}});
    EXPECT_EQ(c->Receive().frame, 1u);
    const auto start = Clock::now();
    EXPECT_EQ(NetErrorOf([&] { c->Receive(); }), c->Describe() + ": connection closed by the peer");
    EXPECT_GE(Since(start), Ms(140));
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (master): idle for 150 ms; closing the session\n"), std::string::npos) << log;
}

TEST(ConnectionServer, aFirstMessageTimeoutDropsAPeerSilentAfterItsHello) {
  ServerOptions o = echoOptions();
  o.firstMessageTimeout = Ms(150);
  testing::internal::CaptureStderr();
  {
    EchoServer echo(o);
    auto c = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    EXPECT_EQ(NetErrorOf([&] { c->Receive(); }), c->Describe() + ": connection closed by the peer");
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (master): no message within 150 ms after the Hello; closing the session\n"),
            std::string::npos)
      << log;
}

TEST(ConnectionServer, aMalformedSessionClosesAloneAndIdleSessionsStay) {
  testing::internal::CaptureStderr();
  {
    EchoServer echo(echoOptions());
    auto good = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    Hello badHello = kMaster;
    badHello.name = "bad";
    auto bad = Connection::Connect("127.0.0.1", echo.server.Port(), badHello, Ms(5000), kMax);
    bad->Send(Message{MessageType::SceneUpdate, 1, payload(5000)});
    EXPECT_EQ(NetErrorOf([&] { bad->Receive(); }),
              bad->Describe() +
                  " reported an error: malformed SceneUpdate message: payload of 5000 bytes exceeds the limit of 4096 bytes");
    // The good session idled longer than the timeout and still works.
    std::this_thread::sleep_for(kTimeout + Ms(100));
    good->Send(Message{MessageType::SceneUpdate, 2, payload(4096)});
    EXPECT_EQ(good->Receive().payload, payload(4096));
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (bad): malformed SceneUpdate message: payload of 5000 bytes exceeds the limit of 4096 bytes; "
                     "closing the session\n"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("(master)"), std::string::npos) << log;
}

TEST(ConnectionServer, refusesAWrongTokenBeforeReadingAnythingElse) {
  testing::internal::CaptureStderr();
  {
    EchoServer echo(echoOptions());
    RawPeer raw(echo.server.Port());
    Hello wrong = kMaster;
    wrong.token = "guess";
    // The Hello and a message behind it in one write: only the Hello is read.
    auto bytes = Encode(Pack(wrong));
    const auto echoMe = Encode(Message{MessageType::SceneUpdate, 1, payload(10)});
    bytes.insert(bytes.end(), echoMe.begin(), echoMe.end());
    raw.write(bytes);
    const Message answer = raw.read();
    EXPECT_EQ(answer.type, MessageType::Refuse);
    EXPECT_EQ(UnpackText(answer), "wrong session token");
    EXPECT_TRUE(raw.closedWithin(Ms(3000)));
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("echo: refused 127.0.0.1:"), std::string::npos) << log;
  EXPECT_NE(log.find(" (master): wrong session token\n"), std::string::npos) << log;
}

TEST(ConnectionServer, aThrowingHandlerClosesOnlyItsSession) {
  testing::internal::CaptureStderr();
  std::vector<std::string> closed;
  {
    EchoServer echo(echoOptions());
    auto c = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    c->Send(Message{MessageType::Register, 1, {}});
    EXPECT_TRUE(NetErrorOf([&] { c->Receive(); }).find("connection closed by the peer") != std::string::npos);
    auto d = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    d->Send(Message{MessageType::FrameDone, 3, {}});
    EXPECT_EQ(d->Receive().frame, 3u);
    d->Close();
    std::this_thread::sleep_for(Ms(100));
    std::lock_guard lock(echo.mutex);
    closed = echo.closed;
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (master): Register handler failed: no registrations here; closing the session\n"),
            std::string::npos)
      << log;
  EXPECT_EQ(closed, (std::vector<std::string>{"master: Register handler failed: no registrations here", "master: bye"}));
}

TEST(ConnectionServer, aSendBeyondTheQueueLimitIsRefused) {
  ServerOptions o = echoOptions();
  o.maxQueuedBytes = 1000;
  testing::internal::CaptureStderr();
  {
    EchoServer echo(o);
    auto c = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    c->Send(Message{MessageType::SceneUpdate, 1, payload(2000)});
    EXPECT_TRUE(NetErrorOf([&] { c->Receive(); }).find("connection closed by the peer") != std::string::npos);
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (master): send queue over its limit (2024 bytes with a SceneUpdate message, limit 1000); "
                     "closing the session\n"),
            std::string::npos)
      << log;
}

}  // namespace
}  // namespace aura::net
