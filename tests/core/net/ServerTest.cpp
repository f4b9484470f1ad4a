// The Server's per-session handling over real loopback sockets: timeouts,
// malformed input, handler failures, the send queue and the session cap.
#include <gtest/gtest.h>

#include "core/net/Connection.h"
#include "support/NetSupport.h"

namespace aura::net {
namespace {

using namespace ::aura::net::test;
using ::aura::test::NetErrorOf;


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
    wrong.nonce = NewNonce();
    raw.write(Encode(Pack(wrong)));
    // A Proof made with a guessed token, and a message behind it in one
    // write: nothing past the Proof is read.
    const Challenge c = Unpack<Challenge>(raw.read());
    auto bytes = Encode(Pack(Proof{ProveToken("guess", Side::Connecting, Role::Master, c.role, wrong.nonce, c.nonce)}));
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

// Beyond maxSessions (Server.maxConnections) a peer is refused at once with
// the reason, while the sessions it would exceed, hellos included, go on.
TEST(ConnectionServer, aPeerBeyondTheSessionCapIsRefusedAtOnce) {
  ServerOptions o = echoOptions();
  o.maxSessions = 2;
  o.timeout = Ms(5000);
  testing::internal::CaptureStderr();
  std::string refusal;
  {
    EchoServer echo(o);
    auto first = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    RawPeer inHello(echo.server.Port());  // holds a place without its hello
    RawPeer third(echo.server.Port());
    const Message m = third.read();
    EXPECT_EQ(m.type, MessageType::Refuse);
    refusal = UnpackText(m);
    EXPECT_TRUE(third.closedWithin(Ms(1000)));
    first->Send(Message{MessageType::FrameDone, 3, {}});
    EXPECT_EQ(first->Receive().frame, 3u);
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_EQ(refusal, "2 connections open, the limit (Server.maxConnections)");
  EXPECT_NE(log.find("echo: refused 127.0.0.1:"), std::string::npos) << log;
  EXPECT_NE(log.find(": 2 connections open, the limit (Server.maxConnections)\n"), std::string::npos) << log;
}

// The idle timeout drops a silent slave from its hello on, naming it; a
// role in idleExempt (the display's master, which only listens) stays.
TEST(ConnectionServer, anIdleTimeoutSparesTheExemptRoles) {
  ServerOptions o = echoOptions();
  o.accepts = {Role::Master, Role::Slave};
  o.idleTimeout = Ms(150);
  o.idleExempt = {Role::Master};
  testing::internal::CaptureStderr();
  {
    EchoServer echo(o);
    auto master = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax);
    auto slave = Connection::Connect("127.0.0.1", echo.server.Port(), kSlave, Ms(5000), kMax);
    const auto start = Clock::now();
    EXPECT_EQ(NetErrorOf([&] { slave->Receive(); }), slave->Describe() + ": connection closed by the peer");
    EXPECT_GE(Since(start), Ms(140));
    std::this_thread::sleep_for(Ms(300));
    master->Send(Message{MessageType::FrameDone, 5, {}});
    EXPECT_EQ(master->Receive().frame, 5u);
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (slave 0): idle for 150 ms; closing the session\n"), std::string::npos) << log;
  EXPECT_EQ(log.find(" (master): idle"), std::string::npos) << log;
}

}  // namespace
}  // namespace aura::net
