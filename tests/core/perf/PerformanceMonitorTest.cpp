// The per-process performance log: scope arithmetic on a controlled clock,
// the CSV layout of docs/performance.md, byte counts against what the peer
// received, and one process (aura-volume) writing its log.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "aura/Error.h"
#include "core/perf/PerformanceMonitor.h"
#include "core/compositing/TcpCommunicator.h"
#include "core/net/Connection.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

using Ms = std::chrono::milliseconds;
constexpr const char* kHeader = "frame,frames,frame_ms,not_measured_ms,bytes_sent,bytes_received";

// A clock the test moves by hand, readable from any thread.
struct FakeClock {
  std::atomic<std::int64_t> ns{0};
  void Advance(double ms) { ns += std::int64_t(ms * 1e6); }
  PerformanceMonitor::Clock Function() {
    return [this] { return std::chrono::nanoseconds(ns.load()); };
  }
};

Config::Performance enabled(const std::string& output, unsigned interval = 1) {
  Config::Performance p;
  p.enabled = true;
  p.interval = interval;
  p.output = output;
  return p;
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The CSV as rows of named cells.
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  explicit Csv(const std::string& path) {
    const auto all = lines(path);
    if (all.empty()) return;
    columns = split(all[0]);
    for (std::size_t i = 1; i < all.size(); ++i) rows.push_back(split(all[i]));
  }
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    return cells;
  }
  std::string At(std::size_t row, const std::string& column) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == column) return rows.at(row).at(c);
    return "no column " + column;
  }
};

std::string logPath(const std::string& test) { return test::TempDir("PerformanceMonitor" + test) + "/perf-%s.csv"; }

TEST(PerformanceMonitor, disabledMonitorOpensNoFileAndRecordsNothing) {
  const std::string dir = test::TempDir("PerformanceMonitorDisabled");
  Config::Performance off = enabled(dir + "/perf-%s.csv");
  off.enabled = false;
  {
    PerformanceMonitor monitor(off, "slave0");
    PerformanceMonitor byDefault;
    EXPECT_FALSE(monitor.Enabled());
    EXPECT_EQ(monitor.Path(), "");
    for (PerformanceMonitor* m : {&monitor, &byDefault}) {
      m->BeginFrame();
      {
        const PerfScope scope(m, "render");
        const PerfScope nested(m, "send", 2);
      }
      m->AddBytesSent(100);
      EXPECT_FALSE(m->InFrame());
      m->EndFrame(0);
      m->Flush();
    }
    const PerfScope none(nullptr, "render");
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(PerformanceMonitor, outputPathTakesTheRoleForPercentS) {
  EXPECT_EQ(PerformanceMonitor::OutputPath("aura-perf-%s.csv", "slave3"), "aura-perf-slave3.csv");
  EXPECT_EQ(PerformanceMonitor::OutputPath("logs/100%%-%s", "display"), "logs/100%-display");
  EXPECT_EQ(PerformanceMonitor::OutputPath("%s.csv", "master"), "master.csv");
}

TEST(PerformanceMonitor, newLogHoldsTheHeaderOfTheFixedColumns) {
  const std::string pattern = logPath("Header");
  PerformanceMonitor monitor(enabled(pattern), "master");
  EXPECT_EQ(monitor.Path(), PerformanceMonitor::OutputPath(pattern, "master"));
  EXPECT_EQ(lines(monitor.Path()), std::vector<std::string>{kHeader});
}

TEST(PerformanceMonitor, scopesAndNotMeasuredAddUpToTheFrame) {
  FakeClock clock;
  PerformanceMonitor monitor(enabled(logPath("Sum")), "slave0", clock.Function());
  clock.Advance(5);  // before the frame: not counted
  monitor.BeginFrame();
  EXPECT_TRUE(monitor.InFrame());
  clock.Advance(1);
  {
    const PerfScope scope(&monitor, "receive");
    clock.Advance(3);
  }
  clock.Advance(0.5);
  {
    const PerfScope scope(&monitor, "opengl");
    clock.Advance(2);
  }
  {
    const PerfScope scope(&monitor, "receive");  // the same phase twice: the times add
    clock.Advance(1.25);
  }
  clock.Advance(2.25);
  monitor.EndFrame(7);
  EXPECT_FALSE(monitor.InFrame());

  const Csv csv(monitor.Path());
  EXPECT_EQ(csv.columns, Csv::split(std::string(kHeader) + ",receive_ms,opengl_ms"));
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.rows[0], Csv::split("7,1,10.000,3.750,0,0,4.250,2.000"));
}

TEST(PerformanceMonitor, nestedScopesGetTheirSelfTimeAndAreNotCountedTwice) {
  FakeClock clock;
  PerformanceMonitor monitor(enabled(logPath("Nested")), "slave0", clock.Function());
  monitor.BeginFrame();
  {
    const PerfScope outer(&monitor, "send_buffer");
    clock.Advance(1);
    {
      const PerfScope readback(&monitor, "readback");
      clock.Advance(2);
    }
    {
      const PerfScope composite(&monitor, "composite");
      clock.Advance(0.5);
      {
        const PerfScope send(&monitor, "send", 1);
        clock.Advance(3);
      }
      const PerfScope other(nullptr, "ignored");  // a disabled scope between them changes nothing
      {
        const PerfScope receive(&monitor, "receive", 1);
        clock.Advance(4);
      }
    }
  }
  clock.Advance(1.5);
  monitor.EndFrame(0);

  const Csv csv(monitor.Path());
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.At(0, "frame_ms"), "12.000");
  EXPECT_EQ(csv.At(0, "send_buffer_ms"), "1.000");
  EXPECT_EQ(csv.At(0, "readback_ms"), "2.000");
  EXPECT_EQ(csv.At(0, "composite_ms"), "0.500");
  EXPECT_EQ(csv.At(0, "step1_send_ms"), "3.000");
  EXPECT_EQ(csv.At(0, "step1_receive_ms"), "4.000");
  EXPECT_EQ(csv.At(0, "not_measured_ms"), "1.500");
}

TEST(PerformanceMonitor, scopesOfAnotherMonitorDoNotTakeNestedTime) {
  FakeClock clock;
  PerformanceMonitor a(enabled(logPath("TwoA")), "a", clock.Function());
  PerformanceMonitor b(enabled(logPath("TwoB")), "b", clock.Function());
  a.BeginFrame();
  b.BeginFrame();
  {
    const PerfScope outer(&a, "outer");
    clock.Advance(1);
    {
      const PerfScope middle(&b, "middle");
      clock.Advance(2);
      const PerfScope inner(&a, "inner");
      clock.Advance(4);
    }
  }
  a.EndFrame(0);
  b.EndFrame(0);
  const Csv ca(a.Path()), cb(b.Path());
  EXPECT_EQ(ca.At(0, "outer_ms"), "3.000");  // 7 minus its nested "inner"
  EXPECT_EQ(ca.At(0, "inner_ms"), "4.000");
  EXPECT_EQ(ca.At(0, "not_measured_ms"), "0.000");
  EXPECT_EQ(cb.At(0, "middle_ms"), "6.000");  // b knows nothing of a's scopes
  EXPECT_EQ(cb.At(0, "not_measured_ms"), "1.000");
}

TEST(PerformanceMonitor, intervalRowsAverageTheTimesAndSumTheBytes) {
  FakeClock clock;
  PerformanceMonitor monitor(enabled(logPath("Interval"), 3), "display", clock.Function());
  for (std::uint64_t f = 0; f < 4; ++f) {
    monitor.BeginFrame();
    {
      const PerfScope scope(&monitor, "compose");
      clock.Advance(double(f + 1));  // 1, 2, 3 | 4
    }
    monitor.AddBytesSent(100 * (f + 1));
    monitor.AddBytesReceived(1000);
    clock.Advance(1);
    monitor.EndFrame(10 + f);
  }
  EXPECT_EQ(lines(monitor.Path()).size(), 2u);  // the header and the first full row
  monitor.Flush();                              // the partial row
  const Csv csv(monitor.Path());
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[0], Csv::split("12,3,3.000,1.000,600,3000,2.000"));
  EXPECT_EQ(csv.rows[1], Csv::split("13,1,5.000,1.000,400,1000,4.000"));
  monitor.Flush();  // nothing new: no row
  EXPECT_EQ(Csv(monitor.Path()).rows.size(), 2u);
}

TEST(PerformanceMonitor, phaseFirstSeenLaterGetsZerosInTheEarlierRows) {
  FakeClock clock;
  PerformanceMonitor monitor(enabled(logPath("Late")), "slave1", clock.Function());
  for (std::uint64_t f = 0; f < 3; ++f) {
    monitor.BeginFrame();
    {
      const PerfScope scope(&monitor, "receive");
      clock.Advance(1);
    }
    if (f == 2) {
      const PerfScope scope(&monitor, "send", 0);
      clock.Advance(2);
    }
    monitor.EndFrame(f);
  }
  const auto text = lines(monitor.Path());
  EXPECT_EQ(text, (std::vector<std::string>{std::string(kHeader) + ",receive_ms,step0_send_ms",
                                            "0,1,1.000,0.000,0,0,1.000,0.000", "1,1,1.000,0.000,0,0,1.000,0.000",
                                            "2,1,3.000,0.000,0,0,1.000,2.000"}));
  EXPECT_FALSE(std::filesystem::exists(monitor.Path() + ".tmp"));
}

TEST(PerformanceMonitor, scopesOnAnotherThreadHaveColumnsButLeaveNotMeasuredAlone) {
  FakeClock clock;
  PerformanceMonitor monitor(enabled(logPath("Thread")), "slave0", clock.Function());
  monitor.BeginFrame();
  std::promise<void> started, advanced;
  std::thread worker([&] {
    const PerfScope scope(&monitor, "composite");
    started.set_value();
    advanced.get_future().wait();
  });
  started.get_future().wait();
  {
    const PerfScope scope(&monitor, "opengl");
    clock.Advance(4);
  }
  clock.Advance(6);
  advanced.set_value();
  worker.join();  // "composite" ends inside the frame, after 10 ms
  monitor.EndFrame(0);
  const Csv csv(monitor.Path());
  EXPECT_EQ(csv.At(0, "frame_ms"), "10.000");
  EXPECT_EQ(csv.At(0, "opengl_ms"), "4.000");
  EXPECT_EQ(csv.At(0, "composite_ms"), "10.000");
  EXPECT_EQ(csv.At(0, "not_measured_ms"), "6.000");
}

TEST(PerformanceMonitor, scopesOutsideAFrameAreDropped) {
  FakeClock clock;
  PerformanceMonitor monitor(enabled(logPath("Outside")), "master", clock.Function());
  {
    const PerfScope setup(&monitor, "setup");
    clock.Advance(50);
  }
  monitor.EndFrame(0);  // no frame open: nothing
  monitor.BeginFrame();
  clock.Advance(2);
  monitor.EndFrame(1);
  {
    const PerfScope finish(&monitor, "wait_ack");
    clock.Advance(50);
  }
  monitor.Flush();
  EXPECT_EQ(lines(monitor.Path()), (std::vector<std::string>{kHeader, "1,1,2.000,2.000,0,0"}));
}

TEST(PerformanceMonitor, beginFrameDiscardsAnOpenFrame) {
  FakeClock clock;
  PerformanceMonitor monitor(enabled(logPath("Restart")), "slave0", clock.Function());
  monitor.BeginFrame();
  {
    const PerfScope scope(&monitor, "receive");
    clock.Advance(5);
  }
  monitor.BeginFrame();  // say the session ended inside the first frame
  clock.Advance(1);
  monitor.EndFrame(3);
  const Csv csv(monitor.Path());
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.At(0, "frame_ms"), "1.000");
  EXPECT_EQ(csv.At(0, "receive_ms"), "0.000");
}

TEST(PerformanceMonitor, frameBoundaryInsideAScopeIsAUsageError) {
  PerformanceMonitor monitor(enabled(logPath("Open")), "slave0");
  monitor.BeginFrame();
  const PerfScope scope(&monitor, "opengl");
  try {
    monitor.EndFrame(0);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::PerformanceMonitor::EndFrame(): the scope \"opengl\" is still open on this thread");
  }
  try {
    monitor.BeginFrame();
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "aura::PerformanceMonitor::BeginFrame(): the scope \"opengl\" is still open on this thread");
  }
}

TEST(PerformanceMonitor, endFrameOnAnotherThreadIsAUsageError) {
  PerformanceMonitor monitor(enabled(logPath("OtherThread")), "slave0");
  monitor.BeginFrame();
  std::string message = "no error";
  std::thread([&] {
    try {
      monitor.EndFrame(0);
    } catch (const UsageError& e) {
      message = e.what();
    }
  }).join();
  EXPECT_EQ(message, "aura::PerformanceMonitor::EndFrame(): called on another thread than BeginFrame()");
}

TEST(PerformanceMonitor, unwritableLogIsAFileErrorNamingIt) {
  const std::string dir = test::TempDir("PerformanceMonitorUnwritable");
  std::filesystem::create_directory(dir + "/taken");  // the log's name is a folder
  try {
    PerformanceMonitor monitor(enabled(dir + "/%s"), "taken");
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/taken: cannot write the performance log (Performance output): " +
                                         std::strerror(EISDIR));
  }
}

// The bytes one side counts are the bytes the other side counts.
TEST(PerformanceMonitor, connectionBytesEqualWhatThePeerReceived) {
  PerformanceMonitor sender(enabled(logPath("ConnSender")), "master");
  PerformanceMonitor receiver(enabled(logPath("ConnReceiver")), "slave0");
  const net::Hello slave{net::kProtocolVersion, net::Role::Slave, "t0ken", "slave 0"};
  const net::Hello master{net::kProtocolVersion, net::Role::Master, "t0ken", "master"};
  net::Listener listener("127.0.0.1", 0, slave, {net::Role::Master}, Ms(5000), 1 << 20);
  auto accepted = std::async(std::launch::async, [&] { return listener.Accept(Ms(5000)); });
  auto client = net::Connection::Connect("127.0.0.1", listener.Port(), master, Ms(5000), 1 << 20);
  auto server = accepted.get();
  client->SetMonitor(&sender);
  server->SetMonitor(&receiver);
  const std::uint64_t sentBefore = client->BytesSent();
  sender.BeginFrame();
  receiver.BeginFrame();
  for (std::size_t n : {0u, 10u, 300000u}) {
    client->Send(net::Message{net::MessageType::SceneUpdate, 1, std::vector<std::byte>(n, std::byte{7})});
    EXPECT_EQ(server->Receive().payload.size(), n);
  }
  server->Send(net::Message{net::MessageType::FrameDone, 1, std::vector<std::byte>(12)});
  client->Receive();
  sender.EndFrame(1);
  receiver.EndFrame(1);
  const std::uint64_t payloadSent = client->BytesSent() - sentBefore;
  EXPECT_EQ(payloadSent, 3 * net::kHeaderSize + 300010);

  const Csv out(sender.Path()), in(receiver.Path());
  EXPECT_EQ(out.At(0, "bytes_sent"), std::to_string(payloadSent));
  EXPECT_EQ(in.At(0, "bytes_received"), std::to_string(payloadSent));
  EXPECT_EQ(in.At(0, "bytes_sent"), std::to_string(net::kHeaderSize + 12));
  EXPECT_EQ(out.At(0, "bytes_received"), in.At(0, "bytes_sent"));
}

TEST(PerformanceMonitor, tcpCommunicatorCountsWireBytesAndTimesEachStep) {
  // Before the communicators: they count into the monitors until they close.
  PerformanceMonitor m0(enabled(logPath("TcpRank0")), "slave0");
  PerformanceMonitor m1(enabled(logPath("TcpRank1")), "slave1");
  TcpCommunicator::Options o;
  o.token = "perf";
  std::vector<std::unique_ptr<TcpCommunicator>> ranks;
  for (int r = 0; r < 2; ++r) ranks.push_back(std::make_unique<TcpCommunicator>(r, 2, o));
  const std::vector<Endpoint> peers{{"127.0.0.1", ranks[0]->Port()}, {"127.0.0.1", ranks[1]->Port()}};
  for (auto& c : ranks) c->SetPeers(peers);
  ranks[0]->SetMonitor(&m0);
  ranks[1]->SetMonitor(&m1);

  m0.BeginFrame();
  m1.BeginFrame();
  ranks[0]->Send(1, 3, std::vector<std::byte>(4096, std::byte{1}));
  EXPECT_EQ(ranks[1]->Receive(0, 3).size(), 4096u);
  ranks[1]->Send(0, 4, std::vector<std::byte>(100, std::byte{2}));
  EXPECT_EQ(ranks[0]->Receive(1, 4).size(), 100u);
  m0.EndFrame(0);
  m1.EndFrame(0);

  constexpr std::size_t kTrailer = 8;  // source rank and tag, after the pixels
  const Csv c0(m0.Path()), c1(m1.Path());
  EXPECT_EQ(c0.At(0, "bytes_sent"), std::to_string(net::kHeaderSize + 4096 + kTrailer));
  EXPECT_EQ(c1.At(0, "bytes_received"), c0.At(0, "bytes_sent"));
  EXPECT_EQ(c1.At(0, "bytes_sent"), std::to_string(net::kHeaderSize + 100 + kTrailer));
  EXPECT_EQ(c0.At(0, "bytes_received"), c1.At(0, "bytes_sent"));
  EXPECT_EQ(c0.columns, Csv::split(std::string(kHeader) + ",step3_send_ms,step4_receive_ms"));
  EXPECT_EQ(c1.columns, Csv::split(std::string(kHeader) + ",step3_receive_ms,step4_send_ms"));
}

// aura-volume in local mode writes aura-perf-local.csv: one row per frame,
// a column per processor of the default viewport.
TEST(PerformanceMonitor, auraVolumeWritesOneRowPerFrame) {
  const std::string dir = test::TempDir("PerformanceMonitorAuraVolume");
  {
    std::ofstream raw(dir + "/cube.raw", std::ios::binary);
    for (int i = 0; i < 8 * 8 * 8; ++i) raw.put(char(i % 251));
  }
  const test::CommandResult r = test::RunCommand(
      std::string(AURA_BINARY_DIR) + "/apps/aura-volume --config " + AURA_SOURCE_DIR +
      "/config/aura.cfg --volume " + dir + "/cube.raw --raw-size 8 8 8 --frames 3 --size 32x32 --out " + dir +
      "/frames --set Performance.enabled=on --set Performance.output=" + dir + "/perf-%s.csv 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  const Csv csv(dir + "/perf-local.csv");
  EXPECT_EQ(csv.columns, Csv::split(std::string(kHeader) + ",application_ms,opengl_ms,present_ms"));
  ASSERT_EQ(csv.rows.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(csv.At(f, "frame"), std::to_string(f));
    EXPECT_GT(std::stod(csv.At(f, "frame_ms")), 0.0);
    EXPECT_GE(std::stod(csv.At(f, "not_measured_ms")), 0.0);
  }
}

}  // namespace
}  // namespace aura

namespace aura {
namespace {

TEST(PerformanceMonitor, inputLatencyGivesTheNearestRankMedianAndP95) {
  PerformanceMonitor monitor(enabled(logPath("Latency")), "display");
  EXPECT_EQ(monitor.InputLatency().count, 0u);
  for (int ms = 20; ms >= 1; --ms) monitor.AddInputLatency(ms);  // 1..20 ms, in any order
  const PerformanceMonitor::Latency l = monitor.InputLatency();
  EXPECT_EQ(l.count, 20u);
  EXPECT_EQ(l.medianMs, 10.0);  // the 10th of 20
  EXPECT_EQ(l.p95Ms, 19.0);     // the 19th of 20
}

TEST(PerformanceMonitor, inputLatencyKeepsOnlyTheNewestSamples) {
  PerformanceMonitor monitor(enabled(logPath("LatencyRing")), "display");
  for (std::size_t i = 0; i < PerformanceMonitor::kMaxLatencies; ++i) monitor.AddInputLatency(1000.0);
  for (std::size_t i = 0; i < PerformanceMonitor::kMaxLatencies; ++i) monitor.AddInputLatency(1.0);
  EXPECT_EQ(monitor.InputLatency().count, PerformanceMonitor::kMaxLatencies);
  EXPECT_EQ(monitor.InputLatency().p95Ms, 1.0);
}

TEST(PerformanceMonitor, inputFramesGiveTheirOwnMedianBesideTheLatency) {
  PerformanceMonitor monitor(enabled(logPath("LatencyFrames")), "display");
  monitor.AddInputLatency(300.0);
  for (const double ms : {250.0, 100.0, 200.0}) monitor.AddInputFrame(ms);
  const PerformanceMonitor::Latency l = monitor.InputLatency();
  EXPECT_EQ(l.count, 1u);
  EXPECT_EQ(l.medianMs, 300.0);
  EXPECT_EQ(l.frames, 3u);
  EXPECT_EQ(l.frameMedianMs, 200.0);
}

TEST(PerformanceMonitor, disabledMonitorKeepsNoLatency) {
  PerformanceMonitor monitor;
  monitor.AddInputLatency(5.0);
  monitor.AddInputFrame(5.0);
  EXPECT_EQ(monitor.InputLatency().count, 0u);
  EXPECT_EQ(monitor.InputLatency().frames, 0u);
}

}  // namespace
}  // namespace aura
