// TLS on every kind of endpoint (Connection, Listener, Server) over real
// loopback sockets, with certificates made at test time: sessions work and
// keep their limits, and each mismatch fails at once with words naming the
// peer: a plain peer of a TLS side, a TLS peer of a plain side, a
// certificate from another CA, and the files TlsContext refuses.
#include <gtest/gtest.h>

#include <future>

#include "core/net/Connection.h"
#include "core/net/TlsContext.h"
#include "support/NetSupport.h"
#include "support/TlsSupport.h"

namespace aura::net {
namespace {

using namespace ::aura::net::test;
using ::aura::test::NetErrorOf;

const ::aura::test::TestCertificates& cluster() {
  static const auto t = ::aura::test::MakeTestCertificates("TlsTest-cluster");
  return t;
}
const ::aura::test::TestCertificates& stranger() {
  static const auto t = ::aura::test::MakeTestCertificates("TlsTest-stranger");
  return t;
}

TlsPtr tlsOf(const ::aura::test::TestCertificates& t) { return TlsContext::Load({t.certificate, t.key, t.ca}); }
// A stranger's certificate and key that trusts the cluster's CA: what a man
// in the middle holds who has no key the cluster's CA signed.
TlsPtr impostor() { return TlsContext::Load({stranger().certificate, stranger().key, cluster().ca}); }

// The NetError text of a failed Accept, and of the Connect beside it.
struct Refusal {
  std::string accept;
  std::string connect;
};
Refusal refusalOf(TlsPtr listenerTls, TlsPtr clientTls) {
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, Ms(2000), kMax, std::move(listenerTls));
  auto accepted = std::async(std::launch::async, [&] { return NetErrorOf([&] { listener.Accept(Ms(5000)); }); });
  Refusal r;
  r.connect = NetErrorOf([&] { Connection::Connect("127.0.0.1", listener.Port(), kMaster, Ms(2000), kMax, clientTls); });
  r.accept = accepted.get();
  return r;
}

TEST(Tls, aListenerAndAConnectionExchangeMessagesOverTls) {
  const TlsPtr tls = tlsOf(cluster());
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, Ms(5000), kMax, tls);
  auto accepted = std::async(std::launch::async, [&] { return listener.Accept(Ms(5000)); });
  auto client = Connection::Connect("127.0.0.1", listener.Port(), kMaster, Ms(5000), kMax, tls);
  auto server = accepted.get();
  EXPECT_EQ(client->PeerHello().name, "slave 0");
  EXPECT_EQ(server->PeerHello().name, "master");
  // Larger than a TLS record (16 KiB), so it arrives in many.
  client->Send(Message{MessageType::SceneUpdate, 41, payload(300000)});
  client->Send(Message{MessageType::FrameDone, 42, {}});
  EXPECT_EQ(server->Receive().payload, payload(300000));
  EXPECT_EQ(server->Receive().frame, 42u);
  server->Send(Message{MessageType::FrameDone, 43, {}});
  EXPECT_EQ(client->Receive().frame, 43u);
  EXPECT_FALSE(server->Poll(Ms(0)));
  client->Close();
  EXPECT_EQ(server->Receive().type, MessageType::Bye);
}

TEST(Tls, aServerEchoesOverTls) {
  ServerOptions o = echoOptions();
  o.maxPayload = kMax;
  o.tls = tlsOf(cluster());
  EchoServer echo(o);
  auto c = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax, o.tls);
  for (std::uint64_t frame = 1; frame <= 3; ++frame) {
    c->Send(Message{MessageType::SceneUpdate, frame, payload(100000)});
    const Message m = c->Receive();
    EXPECT_EQ(m.frame, frame);
    EXPECT_EQ(m.payload, payload(100000));
  }
}

TEST(Tls, aPlainPeerOfATlsListenerIsRefusedInWordsItReads) {
  const Refusal r = refusalOf(tlsOf(cluster()), nullptr);
  EXPECT_TRUE(r.connect.ends_with(" refused us: " + std::string(kTlsRequired))) << r.connect;
  EXPECT_TRUE(r.connect.starts_with("127.0.0.1:")) << r.connect;
  EXPECT_TRUE(r.accept.starts_with("refused 127.0.0.1:")) << r.accept;
  EXPECT_TRUE(r.accept.ends_with(": " + std::string(kTlsRequired))) << r.accept;
}

TEST(Tls, aTlsPeerOfAPlainListenerIsToldThePeerHasNoTls) {
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, Ms(2000), kMax);
  auto accepted = std::async(std::launch::async, [&] { return NetErrorOf([&] { listener.Accept(Ms(5000)); }); });
  const std::string connect =
      NetErrorOf([&] { Connection::Connect("127.0.0.1", listener.Port(), kMaster, Ms(2000), kMax, tlsOf(cluster())); });
  EXPECT_EQ(connect, "connect to " + local(listener.Port()) +
                         ": TLS handshake failed: wrong version number (the peer does not speak TLS: "
                         "Server.tls=\"off\" there?)");
  const std::string accept = accepted.get();
  EXPECT_TRUE(accept.ends_with(": malformed message: a TLS handshake, not an Aura message: the peer has "
                               "Server.tls=\"on\", this side has it off"))
      << accept;
}

TEST(Tls, aPlainPeerOfATlsServerIsRefusedAndLogged) {
  ServerOptions o = echoOptions();
  o.tls = tlsOf(cluster());
  testing::internal::CaptureStderr();
  std::string connect;
  std::uint16_t port = 0;
  {
    EchoServer echo(o);
    port = echo.server.Port();
    connect = NetErrorOf([&] { Connection::Connect("127.0.0.1", port, kMaster, Ms(2000), kMax); });
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_EQ(connect, local(port) + " refused us: " + kTlsRequired);
  EXPECT_NE(log.find("echo: refused 127.0.0.1:"), std::string::npos) << log;
  EXPECT_NE(log.find(": " + std::string(kTlsRequired) + "\n"), std::string::npos) << log;
}

TEST(Tls, aTlsPeerOfAPlainServerIsToldThePeerHasNoTls) {
  testing::internal::CaptureStderr();
  std::string connect;
  std::uint16_t port = 0;
  {
    EchoServer echo(echoOptions());
    port = echo.server.Port();
    connect = NetErrorOf([&] { Connection::Connect("127.0.0.1", port, kMaster, Ms(2000), kMax, tlsOf(cluster())); });
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_EQ(connect, "connect to " + local(port) +
                         ": TLS handshake failed: wrong version number (the peer does not speak TLS: "
                         "Server.tls=\"off\" there?)");
  EXPECT_NE(log.find("malformed message: a TLS handshake, not an Aura message"), std::string::npos) << log;
}

TEST(Tls, aServerCertificateFromAnotherCaIsRefusedByTheClient) {
  const Refusal r = refusalOf(impostor(), tlsOf(cluster()));
  EXPECT_TRUE(r.connect.starts_with("connect to 127.0.0.1:")) << r.connect;
  EXPECT_TRUE(r.connect.ends_with(": TLS handshake failed: certificate verify failed")) << r.connect;
  EXPECT_TRUE(r.accept.starts_with("refused 127.0.0.1:")) << r.accept;
  EXPECT_NE(r.accept.find(": TLS handshake failed: "), std::string::npos) << r.accept;
}

TEST(Tls, aClientCertificateFromAnotherCaIsRefusedByTheServer) {
  const Refusal r = refusalOf(tlsOf(cluster()), impostor());
  EXPECT_TRUE(r.accept.starts_with("refused 127.0.0.1:")) << r.accept;
  EXPECT_TRUE(r.accept.ends_with(": TLS handshake failed: certificate verify failed")) << r.accept;
  // TLS 1.3: the client learns it from the server's alert, after its own
  // handshake completed; either way the connect fails naming the peer.
  EXPECT_NE(r.connect.find("127.0.0.1:"), std::string::npos) << r.connect;
  EXPECT_NE(r.connect.find("unknown ca"), std::string::npos) << r.connect;
}

TEST(Tls, aSilentPeerOfATlsServerIsDroppedAfterTheTimeout) {
  ServerOptions o = echoOptions();
  o.tls = tlsOf(cluster());
  testing::internal::CaptureStderr();
  {
    EchoServer echo(o);
    RawPeer silent(echo.server.Port());
    const auto start = Clock::now();
    EXPECT_TRUE(silent.closedWithin(Ms(3000)));
    EXPECT_GE(Since(start), Ms(190));
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(": no Hello within 200 ms; closing the session\n"), std::string::npos) << log;
}

TEST(Tls, anOversizedMessageAndAnIdleSessionAreClosedAsWithoutTls) {
  ServerOptions o = echoOptions();
  o.tls = tlsOf(cluster());
  o.idleTimeout = Ms(150);
  testing::internal::CaptureStderr();
  {
    EchoServer echo(o);
    auto big = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax, o.tls);
    big->Send(Message{MessageType::SceneUpdate, 1, payload(5000)});
    EXPECT_EQ(NetErrorOf([&] { big->Receive(); }),
              big->Describe() +
                  " reported an error: malformed SceneUpdate message: payload of 5000 bytes exceeds the limit of 4096 bytes");
    auto quiet = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(5000), kMax, o.tls);
    quiet->Send(Message{MessageType::FrameDone, 2, {}});
    EXPECT_EQ(quiet->Receive().frame, 2u);
    const auto start = Clock::now();
    EXPECT_EQ(NetErrorOf([&] { quiet->Receive(); }), quiet->Describe() + ": connection closed by the peer");
    EXPECT_GE(Since(start), Ms(140));
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find(" (master): malformed SceneUpdate message: payload of 5000 bytes exceeds the limit of 4096 bytes; "
                     "closing the session\n"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find(" (master): idle for 150 ms; closing the session\n"), std::string::npos) << log;
}

TEST(Tls, aTlsPeerBeyondMaxConnectionsIsClosed) {
  ServerOptions o = echoOptions();
  o.tls = tlsOf(cluster());
  o.maxSessions = 1;
  o.timeout = Ms(2000);
  testing::internal::CaptureStderr();
  std::string second;
  {
    EchoServer echo(o);
    auto first = Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(2000), kMax, o.tls);
    second = NetErrorOf([&] { Connection::Connect("127.0.0.1", echo.server.Port(), kMaster, Ms(2000), kMax, o.tls); });
    EXPECT_EQ(second, "connect to " + local(echo.server.Port()) +
                          ": TLS handshake failed: the peer closed the connection");
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("1 connections open, the limit (Server.maxConnections)"), std::string::npos) << log;
}

TEST(Tls, theContextNamesTheFileItCannotUse) {
  const auto& a = cluster();
  const auto& b = stranger();
  const auto error = [](const TlsFiles& files) {
    try {
      TlsContext::Load(files);
    } catch (const TlsFileError& e) {
      return e.attribute + ": " + e.what();
    }
    return std::string("(no TlsFileError)");
  };
  EXPECT_EQ(error({a.certificate, b.key, a.ca}),
            "Server.key: " + b.key + ": does not match Server.certificate " + a.certificate);
  EXPECT_EQ(error({a.dir + "/missing.pem", a.key, a.ca}), "Server.certificate: " + a.dir + "/missing.pem: cannot be read");
  EXPECT_EQ(error({a.key, a.key, a.ca}).rfind("Server.certificate: " + a.key + ": not a PEM certificate (", 0), 0u);
  EXPECT_EQ(error({a.certificate, a.certificate, a.ca}).rfind("Server.key: " + a.certificate + ": not a PEM private key (", 0), 0u);
  EXPECT_EQ(error({a.certificate, a.key, ""}), "Server.ca: empty path (Server tls=\"on\" needs it)");
  EXPECT_EQ(error({a.certificate, a.key, "/dev/zero"}), "Server.ca: /dev/zero: not a regular file");
  EXPECT_EQ(error({a.dir, a.key, a.ca}), "Server.certificate: " + a.dir + ": not a regular file");
}

}  // namespace
}  // namespace aura::net
