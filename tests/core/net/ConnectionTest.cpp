// Connection and Listener over real loopback sockets (the Server's
// per-session handling: ServerTest.cpp).
#include <gtest/gtest.h>

#include <future>
#include <mutex>
#include <thread>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it

#include <boost/asio.hpp>

#include "core/net/Connection.h"
#include "support/NetSupport.h"
#include "support/TestSupport.h"
#include "core/net/Server.h"

namespace aura::net {
namespace {

using namespace ::aura::net::test;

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
            "connect to " + local(listener.Port()) + ": " + "the peer did not prove the session token (a wrong token, or not an Aura service of this session)");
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
  EXPECT_GT(p.client->BytesSent(), Encode(Pack(kMaster)).size() + Encode(Pack(Proof{})).size());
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
  // The client sends Hello and Proof; the listener Challenge and Welcome.
  const std::uint64_t hello = Encode(Pack(kMaster)).size() + Encode(Pack(Proof{})).size();
  const std::uint64_t welcome = Encode(Pack(Challenge{kProtocolVersion, Role::Slave, "slave 0"})).size() +
                                Encode(Pack(Welcome{kProtocolVersion, Role::Slave, "slave 0"})).size();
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

// compress="auto" rates a link by it: the kernel's measure, from the ACKs.
TEST(Connection, deliveryRateIsTheKernelsMeasureWhileOpen) {
  Pair p;
  p.client->Send(Message{MessageType::SceneUpdate, 1, payload(700000)});
  EXPECT_EQ(p.server->Receive().payload.size(), 700000u);
  p.server->Send(Message{MessageType::FrameDone, 1, {}});
  p.client->Receive();  // by now the pixels were acknowledged
  const auto rate = p.client->DeliveryRate();
  ASSERT_TRUE(rate);
  EXPECT_GT(*rate, 1e6);  // loopback: far above 1 MB/s
  p.client->Close();
  EXPECT_FALSE(p.client->DeliveryRate());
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

TEST(Connection, connectTimesOutWhenNoChallengeComes) {
  // The kernel completes the TCP handshake for a listening socket that
  // never accepts, so only the answer to the Hello is missing.
  asio::io_context io;
  tcp::acceptor mute(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  const std::uint16_t port = mute.local_endpoint().port();
  const auto start = Clock::now();
  EXPECT_EQ(NetErrorOf([&] { Connection::Connect("127.0.0.1", port, kMaster, kTimeout, kMax); }),
            "connect to " + local(port) + ": timed out after 200 ms waiting for the Challenge");
  EXPECT_GE(Since(start), Ms(190));
  EXPECT_LT(Since(start), Ms(1500));
}

// A fake service (a fake ARS or display) that does not hold the token: the
// token is in none of the bytes it receives, its made-up proof is refused,
// and it never gets a Proof it could use.
TEST(Connection, aFakeServiceLearnsNothingOfTheTokenAndIsRefused) {
  asio::io_context io;
  tcp::acceptor fake(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  const std::uint16_t port = fake.local_endpoint().port();
  auto client = std::async(std::launch::async, [&] {
    return NetErrorOf([&] { Connection::Connect("127.0.0.1", port, kMaster, Ms(5000), kMax); });
  });
  tcp::socket socket(io);
  fake.accept(socket);
  std::vector<std::byte> received;
  Decoder decoder(kMax);
  const auto next = [&] {
    Message m;
    std::array<std::byte, 512> buf;
    while (decoder.Next(m) == DecodeStatus::NeedMore) {
      const std::size_t n = socket.read_some(asio::buffer(buf));
      received.insert(received.end(), buf.begin(), buf.begin() + std::ptrdiff_t(n));
      decoder.Feed(std::span(buf.data(), n));
    }
    return m;
  };
  const Hello hello = Unpack<Hello>(next());
  EXPECT_EQ(hello.name, "master");
  asio::write(socket, asio::buffer(Encode(Pack(Challenge{kProtocolVersion, Role::Ars, "aura-ars", NewNonce(), {}}))));
  const Message answer = next();
  EXPECT_EQ(answer.type, MessageType::Refuse);
  EXPECT_EQ(UnpackText(answer), "wrong session token");
  EXPECT_EQ(client.get(), "connect to " + local(port) + ": " +
                              "the peer did not prove the session token (a wrong token, or not an Aura service of "
                              "this session)");
  const std::string bytes(reinterpret_cast<const char*>(received.data()), received.size());
  EXPECT_EQ(bytes.find(kMaster.token), std::string::npos);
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

}  // namespace
}  // namespace aura::net
