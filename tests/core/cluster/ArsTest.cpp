// The ARS as a real aura-ars process on an ephemeral loopback port.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <future>
#include <set>
#include <sstream>
#include <thread>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it

#include <boost/asio.hpp>

#include "aura/Config.h"
#include "core/cluster/ArsClient.h"
#include "core/net/Handshake.h"
#include "support/TestSupport.h"

extern char** environ;

namespace aura {
namespace {

using net::NetError;
using Ms = std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

const std::string kArs = std::string(AURA_BINARY_DIR) + "/apps/aura-ars";

using ::aura::test::NetErrorOf;
using ::aura::test::Since;

// An aura-ars process; killed when the guard goes, whatever the test did.
class ArsProcess {
 public:
  ArsProcess(const std::string& name, std::vector<std::string> args) {
    logPath_ = test::TempDir("ars-" + name) + "/stderr.log";
    int out[2];
    // Close-on-exec, so no other child inherits the pipe; dup2 clears it on fd 1.
    if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    posix_spawn_file_actions_addclose(&actions, out[1]);
    posix_spawn_file_actions_addopen(&actions, 2, logPath_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    args.insert(args.begin(), kArs);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, kArs.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(out[1]);
    stdout_ = out[0];
    if (rc != 0) {
      pid_ = -1;
      throw std::runtime_error("cannot start " + kArs);
    }
  }
  ~ArsProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (stdout_ >= 0) ::close(stdout_);
  }

  // The first line on stdout, or "" if none came within the limit.
  std::string firstLine(Ms limit = Ms(10000)) {
    std::string line;
    const auto start = Clock::now();
    while (Since(start) < limit) {
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char c;
      if (::read(stdout_, &c, 1) != 1) break;
      if (c == '\n') return line;
      line += c;
    }
    return line;
  }

  // Waits for the listening line; returns the port.
  std::uint16_t port() {
    const std::string prefix = "aura-ars: listening on 127.0.0.1:";
    const std::string line = firstLine();
    if (line.rfind(prefix, 0) != 0) throw std::runtime_error("aura-ars said \"" + line + "\"; log: " + log());
    return std::uint16_t(std::stoi(line.substr(prefix.size())));
  }

  std::string log() const {
    std::ifstream in(logPath_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  // True once the log holds `text` (it is written as things happen).
  bool waitForLog(const std::string& text, Ms limit = Ms(5000)) const {
    const auto start = Clock::now();
    while (Since(start) < limit) {
      if (log().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(Ms(10));
    }
    return false;
  }

  // The exit status, or -1 if it did not exit within the limit.
  int wait(Ms limit = Ms(5000)) {
    const auto start = Clock::now();
    while (Since(start) < limit) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(Ms(10));
    }
    return -1;
  }
  void signal(int s) { ::kill(pid_, s); }

 private:
  pid_t pid_ = -1;
  int stdout_ = -1;
  std::string logPath_;
};

class Ars : public testing::Test {
 protected:
  void SetUp() override { ::unsetenv("AURA_TOKEN"); }

  // Starts aura-ars for `expect` slaves; the test's Config points at it.
  ArsProcess& start(unsigned expect, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--expect", std::to_string(expect), "--port", "0",
                                     "--set", "Server.timeoutMs=" + std::to_string(timeoutMs)};
    args.insert(args.end(), extra.begin(), extra.end());
    process_ = std::make_unique<ArsProcess>(testing::UnitTest::GetInstance()->current_test_info()->name(), args);
    port_ = process_->port();
    config.server.ars = Endpoint{"127.0.0.1", port_};
    config.server.timeoutMs = timeoutMs;
    return *process_;
  }
  std::string arsName() const { return "127.0.0.1:" + std::to_string(port_) + " (aura-ars)"; }

  // A slave's connection with Register sent and Registered read.
  std::unique_ptr<net::Connection> registerRaw(std::uint16_t port, int hint, net::Registered& out,
                                               const std::string& host = "127.0.0.1") {
    auto c = net::Connection::Connect("127.0.0.1", port_, {net::kProtocolVersion, net::Role::Slave, config.server.token, "slave"},
                                      Ms(5000), 1 << 20);
    c->Send(net::Pack(net::Register{host, port, hint}));
    out = net::Unpack<net::Registered>(c->Receive());
    return c;
  }

  // Registers `host`:`port` from the source address `source` (any of
  // 127.0.0.0/8 reaches the ARS; net::Connection lets the kernel pick),
  // by hand; returns the socket, open, and the first message after Registered.
  struct RawSlave {
    std::unique_ptr<boost::asio::io_context> io = std::make_unique<boost::asio::io_context>();
    boost::asio::ip::tcp::socket socket{*io};
    net::Decoder decoder{1 << 20};
    net::Message next() {
      net::Message m;
      std::array<std::byte, 512> buf;
      while (decoder.Next(m) == net::DecodeStatus::NeedMore)
        decoder.Feed(std::span(buf.data(), socket.read_some(boost::asio::buffer(buf))));
      return m;
    }
  };
  std::unique_ptr<RawSlave> registerFrom(const std::string& source, const std::string& host, std::uint16_t port) {
    auto s = std::make_unique<RawSlave>();
    s->socket.open(boost::asio::ip::tcp::v4());
    s->socket.bind({boost::asio::ip::make_address(source), 0});
    s->socket.connect({boost::asio::ip::make_address("127.0.0.1"), port_});
    net::HelloConnector hello({net::kProtocolVersion, net::Role::Slave, config.server.token, "slave"});
    const auto write = [&](const net::Message& m) { boost::asio::write(s->socket, boost::asio::buffer(net::Encode(m))); };
    write(hello.HelloMessage());
    write(hello.Answer(s->next()));
    write(net::Pack(net::Register{host, port, -1}));
    EXPECT_EQ(s->next().type, net::MessageType::Welcome);
    EXPECT_EQ(s->next().type, net::MessageType::Registered);
    return s;
  }

  unsigned timeoutMs = 2000;
  Config config;
  std::unique_ptr<ArsProcess> process_;
  std::uint16_t port_ = 0;
};

TEST_F(Ars, ranksFollowRegistrationOrderAndEverySlaveGetsTheSameTable) {
  auto& ars = start(4);
  std::vector<std::unique_ptr<net::Connection>> slaves;
  for (unsigned i = 0; i < 4; ++i) {
    net::Registered r;
    slaves.push_back(registerRaw(std::uint16_t(6000 + i), -1, r));
    EXPECT_EQ(r.rank, i);
    EXPECT_EQ(r.worldSize, 4u);
  }
  const std::vector<Endpoint> expected = {
      {"127.0.0.1", 6000}, {"127.0.0.1", 6001}, {"127.0.0.1", 6002}, {"127.0.0.1", 6003}};
  for (auto& s : slaves) EXPECT_EQ(net::Unpack<net::SessionTable>(s->Receive()).slaves, expected);
  EXPECT_TRUE(ars.waitForLog("aura-ars: session complete: 4 slaves, access point 127.0.0.1:6000\n")) << ars.log();
  EXPECT_NE(ars.log().find("aura-ars: slave 3 registered: 127.0.0.1:6003 (4 of 4)\n"), std::string::npos);
}

TEST_F(Ars, concurrentClientsGetDistinctRanksAndIdenticalTables) {
  start(4);
  std::vector<std::future<ArsRegistration>> futures;
  for (unsigned i = 0; i < 4; ++i)
    futures.push_back(std::async(std::launch::async, [this, i] {
      return ArsClient::Register(config, "127.0.0.1", std::uint16_t(7000 + i));
    }));
  std::vector<ArsRegistration> regs;
  for (auto& f : futures) regs.push_back(f.get());
  std::set<unsigned> ranks;
  for (unsigned i = 0; i < 4; ++i) {
    ranks.insert(regs[i].rank);
    EXPECT_EQ(regs[i].worldSize, 4u);
    EXPECT_EQ(regs[i].table, regs[0].table);
    EXPECT_EQ(regs[i].table[regs[i].rank], (Endpoint{"127.0.0.1", std::uint16_t(7000 + i)}));
    EXPECT_TRUE(regs[i].connection->IsOpen());
  }
  EXPECT_EQ(ranks, (std::set<unsigned>{0, 1, 2, 3}));
}

TEST_F(Ars, aRegistrationBeyondTheExpectedCountIsRefused) {
  auto& ars = start(2);
  auto a = std::async(std::launch::async, [this] { return ArsClient::Register(config, "127.0.0.1", 6000); });
  auto b = ArsClient::Register(config, "127.0.0.1", 6001);
  a.get();
  EXPECT_EQ(NetErrorOf([&] { ArsClient::Register(config, "127.0.0.1", 6002); }),
            arsName() + " refused us: session full: 2 of 2 slaves registered");
  EXPECT_TRUE(ars.waitForLog("session full: 2 of 2 slaves registered\n")) << ars.log();
}

TEST_F(Ars, rankHintsAreHonouredAndBadOnesRefused) {
  start(3);
  net::Registered r;
  auto two = registerRaw(6000, 2, r);
  EXPECT_EQ(r.rank, 2u);
  auto zero = registerRaw(6001, -1, r);
  EXPECT_EQ(r.rank, 0u);
  EXPECT_EQ(NetErrorOf([&] { registerRaw(6002, 5, r); }), arsName() + " refused us: rank hint 5 is out of range [0, 2]");
  EXPECT_EQ(NetErrorOf([&] { registerRaw(6002, 2, r); }), arsName() + " refused us: rank 2 is already taken by 127.0.0.1:6000");
  EXPECT_EQ(NetErrorOf([&] { registerRaw(6000, -1, r); }),
            arsName() + " refused us: 127.0.0.1:6000 is already registered as rank 2");
  auto one = registerRaw(6002, 1, r);
  EXPECT_EQ(r.rank, 1u);
  const std::vector<Endpoint> expected = {{"127.0.0.1", 6001}, {"127.0.0.1", 6002}, {"127.0.0.1", 6000}};
  EXPECT_EQ(net::Unpack<net::SessionTable>(two->Receive()).slaves, expected);
}

TEST_F(Ars, aSlaveWithoutAHostIsRecordedAtTheAddressItRegistersFrom) {
  auto& ars = start(3);
  const auto fromSeven = registerFrom("127.0.0.7", "", 6000);
  ASSERT_TRUE(ars.waitForLog("aura-ars: slave 0 registered: 127.0.0.7:6000 (1 of 3)\n")) << ars.log();
  // An explicit address is kept, whatever the source.
  const auto explicitHost = registerFrom("127.0.0.8", "10.1.2.3", 6001);
  auto last = ArsClient::Register(config, "", 6002);
  const std::vector<Endpoint> expected = {{"127.0.0.7", 6000}, {"10.1.2.3", 6001}, {"127.0.0.1", 6002}};
  EXPECT_EQ(last.table, expected);
  EXPECT_EQ(last.pixels[0], (Endpoint{"127.0.0.7", 0}));
  EXPECT_EQ(net::Unpack<net::SessionTable>(fromSeven->next()).slaves, expected);
  EXPECT_EQ(ArsClient::QueryAccessPoint(config).endpoint, (Endpoint{"127.0.0.7", 6000}));
}

TEST_F(Ars, aWildcardAdvertisedAddressIsRefusedWithTheReason) {
  auto& ars = start(1);
  net::Registered r;
  const std::string reason =
      " is a wildcard, which no peer can connect to (set Server.advertise to an address the peers reach, or leave "
      "it empty for the address this registration comes from)";
  for (const std::string wildcard : {"0.0.0.0", "::", "[::]"})
    EXPECT_EQ(NetErrorOf([&] { registerRaw(6000, -1, r, wildcard); }),
              arsName() + " refused us: advertised address " + wildcard + reason);
  EXPECT_TRUE(ars.waitForLog("aura-ars: refused Register of 0.0.0.0:6000 from 127.0.0.1:")) << ars.log();
  EXPECT_NE(ars.log().find(" (slave): advertised address 0.0.0.0" + reason + "\n"), std::string::npos) << ars.log();
  // The session is not affected.
  EXPECT_EQ(ArsClient::Register(config, "127.0.0.1", 6000).worldSize, 1u);
}

TEST_F(Ars, theMasterGetsRankZerosAddressOnceTheSessionIsComplete) {
  auto& ars = start(2);
  auto early = std::async(std::launch::async, [this] { return ArsClient::QueryAccessPoint(config); });
  ASSERT_TRUE(ars.waitForLog("(master) waits for the session (0 of 2 slaves registered)\n")) << ars.log();
  auto b = std::async(std::launch::async, [this] { return ArsClient::Register(config, "127.0.0.1", 6101, 1); });
  auto a = ArsClient::Register(config, "127.0.0.1", 6100);
  EXPECT_EQ(a.rank, 0u);
  EXPECT_EQ(b.get().rank, 1u);
  const ArsAccessPoint ap = early.get();
  EXPECT_EQ(ap.endpoint, (Endpoint{"127.0.0.1", 6100}));
  EXPECT_EQ(ap.worldSize, 2u);
  // Asked after completion, it answers at once.
  const auto start = Clock::now();
  EXPECT_EQ(ArsClient::QueryAccessPoint(config).endpoint, (Endpoint{"127.0.0.1", 6100}));
  EXPECT_LT(Since(start), Ms(1000));
}

TEST_F(Ars, aMasterQueryTimesOutWhileTheSessionIsIncomplete) {
  start(2);
  EXPECT_EQ(NetErrorOf([&] { ArsClient::QueryAccessPoint(config, Ms(200)); }),
            arsName() + ": no AccessPoint within 200 ms (the session is not complete)");
}

TEST_F(Ars, aWrongTokenAndGarbageAreRefusedWhileTheSessionKeepsWorking) {
  config.server.token = "s3cret";
  auto& ars = start(2, {"--set", "Server.token=s3cret"});
  auto first = std::async(std::launch::async, [this] { return ArsClient::Register(config, "127.0.0.1", 6000); });
  ASSERT_TRUE(ars.waitForLog("aura-ars: slave 0 registered: 127.0.0.1:6000 (1 of 2)\n")) << ars.log();

  Config intruder = config;
  intruder.server.token = "guess";
  EXPECT_EQ(NetErrorOf([&] { ArsClient::QueryAccessPoint(intruder); }),
            "connect to 127.0.0.1:" + std::to_string(port_) +
                ": the peer did not prove the session token (a wrong token, or not an Aura service of this session)");
  {
    boost::asio::io_context io;
    boost::asio::ip::tcp::socket garbage(io);
    garbage.connect({boost::asio::ip::make_address("127.0.0.1"), port_});
    boost::asio::write(garbage, boost::asio::buffer(std::string("GET / HTTP/1.1\r\nHost: ars\r\n\r\n")));
    // The ARS answers with a Refuse and closes.
    std::string answer;
    boost::system::error_code ec;
    std::array<char, 256> buf;
    while (!ec) answer.append(buf.data(), garbage.read_some(boost::asio::buffer(buf), ec));
    EXPECT_EQ(ec, boost::asio::error::eof);
    EXPECT_NE(answer.find("malformed message: bad magic 0x20544547"), std::string::npos);
  }
  const auto second = ArsClient::Register(config, "127.0.0.1", 6001);
  EXPECT_EQ(first.get().table, second.table);
  EXPECT_EQ(ArsClient::QueryAccessPoint(config).endpoint, (Endpoint{"127.0.0.1", 6000}));
  const std::string log = ars.log();
  EXPECT_NE(log.find(" (master): wrong session token\n"), std::string::npos) << log;
  EXPECT_NE(log.find(": malformed message: bad magic 0x20544547 (expected 0x41525541, \"AURA\"); closing the session\n"),
            std::string::npos)
      << log;
}

TEST_F(Ars, aSlaveThatDisconnectsIsLoggedAndTheArsKeepsServing) {
  auto& ars = start(2);
  net::Registered r;
  registerRaw(6000, -1, r)->Close();
  EXPECT_TRUE(ars.waitForLog("aura-ars: slave 0 (127.0.0.1:6000) disconnected; rank 0 is free again\n")) << ars.log();
  // Its rank is taken again, and the session completes.
  auto a = std::async(std::launch::async, [this] { return ArsClient::Register(config, "127.0.0.1", 6200); });
  ASSERT_TRUE(ars.waitForLog("aura-ars: slave 0 registered: 127.0.0.1:6200 (1 of 2)\n")) << ars.log();
  auto b = std::async(std::launch::async, [this] { return ArsClient::Register(config, "127.0.0.1", 6201); });
  const auto zero = a.get();  // stays registered while rank 1 leaves
  auto bReg = b.get();
  EXPECT_EQ(bReg.rank, 1u);
  bReg.connection.reset();
  EXPECT_TRUE(ars.waitForLog("aura-ars: slave 1 (127.0.0.1:6201) disconnected\n")) << ars.log();
  EXPECT_EQ(ArsClient::QueryAccessPoint(config).endpoint, (Endpoint{"127.0.0.1", 6200}));
}

TEST_F(Ars, silentAndHalfSentClientsAreDroppedAfterTheTimeout) {
  timeoutMs = 300;
  auto& ars = start(1);
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket silent(io), half(io);
  silent.connect({boost::asio::ip::make_address("127.0.0.1"), port_});
  half.connect({boost::asio::ip::make_address("127.0.0.1"), port_});
  boost::asio::write(half, boost::asio::buffer(std::string("AURA\x05\x00", 6)));
  const auto start = Clock::now();
  std::array<char, 64> buf;
  boost::system::error_code ec;
  silent.read_some(boost::asio::buffer(buf), ec);
  EXPECT_EQ(ec, boost::asio::error::eof);
  half.read_some(boost::asio::buffer(buf), ec);
  EXPECT_EQ(ec, boost::asio::error::eof);
  EXPECT_GE(Since(start), Ms(250));
  EXPECT_LT(Since(start), Ms(3000));
  EXPECT_TRUE(ars.waitForLog(": no Hello within 300 ms; closing the session\n")) << ars.log();
  // A slave can still register afterwards.
  EXPECT_EQ(ArsClient::Register(config, "127.0.0.1", 6000).worldSize, 1u);
}

TEST_F(Ars, exitsCleanlyOnSigterm) {
  auto& ars = start(2);
  auto slave = std::async(std::launch::async, [this] {
    return NetErrorOf([&] { ArsClient::Register(config, "127.0.0.1", 6000); });
  });
  ASSERT_TRUE(ars.waitForLog("aura-ars: slave 0 registered: 127.0.0.1:6000 (1 of 2)\n")) << ars.log();
  ars.signal(SIGTERM);
  EXPECT_EQ(ars.wait(), 0);
  EXPECT_TRUE(ars.log().ends_with("aura-ars: stopping (SIGTERM)\n")) << ars.log();
  EXPECT_EQ(slave.get(), arsName() + ": connection closed by the peer");
}

TEST_F(Ars, badCommandLinesExitWithAnError) {
  {
    ArsProcess bad("bad-expect", {"--expect", "0"});
    EXPECT_NE(bad.wait(), 0);
    EXPECT_NE(bad.log().find("--expect: Value 0 not in range 1 to 4096"), std::string::npos) << bad.log();
  }
  {
    ArsProcess bad("bad-set", {"--expect", "1", "--set", "Server.timeoutMs=0"});
    EXPECT_EQ(bad.wait(), 1);
    EXPECT_TRUE(bad.log().starts_with("aura-ars: error: command line:0: Server.timeoutMs: ")) << bad.log();
  }
}

}  // namespace
}  // namespace aura
