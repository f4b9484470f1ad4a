// Heartbeats over real loopback sockets: a peer that stops sending is named
// by its silence, one that is slow but alive is not dropped, and the wait for
// an answer keeps its own bound (docs/protocol.md, "Heartbeats").
#include <gtest/gtest.h>

#include <future>
#include <thread>

#include "core/net/Connection.h"
#include "support/NetSupport.h"

namespace aura::net {
namespace {

using namespace ::aura::net::test;
using ::aura::test::NetErrorOf;

constexpr Ms kSilence{200};

// A listener for master peers and a connected master client.
struct Pair {
  Listener listener{"127.0.0.1", 0, kSlave, {Role::Master}, Ms(5000), kMax};
  std::unique_ptr<Connection> server;
  std::unique_ptr<Connection> client;

  Pair() {
    auto accepted = std::async(std::launch::async, [&] { return listener.Accept(Ms(5000)); });
    client = Connection::Connect("127.0.0.1", listener.Port(), kMaster, Ms(5000), kMax);
    server = accepted.get();
  }
};

// The peer completed its hello and then sends nothing, heartbeats neither:
// named after the silence limit, not after the (longer) wait for an answer,
// and named as silent too where both end together (rank 0 on its master).
TEST(Heartbeat, aPeerThatGoesSilentIsNamedAfterTheSilenceLimit) {
  for (const Ms wait : {Ms(5000), kSilence}) {
    Pair p;
    p.client->StartHeartbeat(kSilence);
    p.client->SetTimeout(wait);
    EXPECT_EQ(NetErrorOf([&] { p.client->Receive(); }), p.client->Describe() + ": silent for 200 ms") << wait.count();
    EXPECT_FALSE(p.client->IsOpen());
  }
}

// Both ends beat; the peer answers after five silence limits: it is heard
// all along (its heartbeats arrive) and its answer is taken.
TEST(Heartbeat, aSlowPeerThatBeatsIsNotDropped) {
  Pair p;
  p.client->StartHeartbeat(kSilence);
  p.server->StartHeartbeat(kSilence);
  p.client->SetTimeout(Ms(5000));
  const std::uint64_t before = p.client->BytesReceived();
  auto answer = std::async(std::launch::async, [&] {
    std::this_thread::sleep_for(5 * kSilence);
    p.server->Send(Message{MessageType::FrameDone, 7, {}});
  });
  const Message m = p.client->Receive();
  answer.get();
  EXPECT_EQ(m.type, MessageType::FrameDone);
  EXPECT_EQ(m.frame, 7u);
  // The FrameDone and at least one Heartbeat, which Receive did not return.
  EXPECT_GE(p.client->BytesReceived() - before, 2 * kHeaderSize);
  EXPECT_TRUE(p.client->IsOpen());
  // The server heard the client's heartbeats too, and none was a message.
  EXPECT_FALSE(p.server->Poll(Ms(0)).has_value());
}

// Heartbeats do not lengthen the wait for an answer: Timeout() bounds it.
TEST(Heartbeat, theWaitForAnAnswerKeepsItsBound) {
  Pair p;
  p.client->StartHeartbeat(kSilence);
  p.server->StartHeartbeat(kSilence);
  p.client->SetTimeout(Ms(600));
  EXPECT_EQ(NetErrorOf([&] { p.client->Receive(); }), p.client->Describe() + ": receive timed out after 600 ms");
  // Between messages a timed-out wait leaves the connection open.
  EXPECT_TRUE(p.client->IsOpen());
  EXPECT_FALSE(p.client->Poll(Ms(3) * kSilence.count()).has_value());
}

ServerOptions beatingOptions() {
  ServerOptions o = echoOptions();
  o.heartbeat = {Role::Master};
  return o;
}

// A Server session of a heartbeat role beats to a quiet peer, and a peer
// that beats back stays, though it sends no message for many limits.
TEST(HeartbeatServer, aQuietPeerThatBeatsStaysAndOneThatDoesNotIsDropped) {
  testing::internal::CaptureStderr();
  std::vector<std::string> closed;
  {
    EchoServer echo(beatingOptions());
    auto beating = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    beating->StartHeartbeat(kSilence);
    auto silent = Connection::Connect("127.0.0.1", echo.server.Port(),
                                      Hello{kProtocolVersion, Role::Master, "t0ken", "silent master"}, Ms(5000), kMax);
    // The server's heartbeats keep the beating client's silence limit met.
    EXPECT_FALSE(beating->Poll(5 * kSilence).has_value());
    EXPECT_EQ(NetErrorOf([&] { silent->Receive(); }), silent->Describe() + ": connection closed by the peer");
    beating->Send(Message{MessageType::FrameDone, 3, {}});
    EXPECT_EQ(beating->Receive().frame, 3u);  // the echo: no Heartbeat reached the handler
    std::lock_guard lock(echo.mutex);
    closed = echo.closed;
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (silent master): silent for 200 ms; closing the session\n"), std::string::npos) << log;
  EXPECT_EQ(log.find(" (master): silent"), std::string::npos) << log;
  EXPECT_EQ(closed, std::vector<std::string>{"silent master: silent for 200 ms"});
}

// Heartbeats keep a peer from being silent, not from being idle.
TEST(HeartbeatServer, heartbeatsAreNoMessageForTheIdleTimeout) {
  ServerOptions o = beatingOptions();
  o.idleTimeout = Ms(600);
  testing::internal::CaptureStderr();
  {
    EchoServer echo(o);
    auto c = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    c->StartHeartbeat(kSilence);
    EXPECT_EQ(NetErrorOf([&] { c->Receive(); }), c->Describe() + ": connection closed by the peer");
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (master): idle for 600 ms; closing the session\n"), std::string::npos) << log;
}

TEST(HeartbeatServer, aHeartbeatWithAPayloadIsMalformed) {
  testing::internal::CaptureStderr();
  {
    EchoServer echo(beatingOptions());
    RawPeer raw(echo.server.Port());
    raw.hello(kMaster);
    raw.write(Encode(Message{MessageType::Heartbeat, 0, payload(4)}));
    EXPECT_TRUE(raw.closedWithin(Ms(3000)));
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (master): malformed Heartbeat message: payload of 4 bytes exceeds the limit of 0 bytes; "
                     "closing the session\n"),
            std::string::npos)
      << log;
}

}  // namespace
}  // namespace aura::net
