// transmit as the master of a one-slave loopback session: the slave's
// session shows what arrived and sends the acknowledgements.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <thread>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Scene.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "core/cluster/FramePackets.h"
#include "core/cluster/SceneCodec.h"
#include "core/net/Connection.h"
#include "displayserver/DisplayServer.h"
#include "support/CompositingSupport.h"
#include "support/LoopbackCluster.h"
#include "support/SceneEquality.h"
#include "support/SceneSupport.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

constexpr std::size_t kTextureBytes = 16 * 16 * 16;
using Params = std::map<std::string, std::string>;

// A one-slave session whose master chain is `transmit` (with `params`): its
// Configure connects to rank 0, whose session the test then plays.
struct Transmitting {
  test::LoopbackCluster cluster;
  Environment env;
  ClusterSession& slave;
  Scene scene;

  explicit Transmitting(const Params& params = {}, unsigned framesInFlight = 2, unsigned timeoutMs = 3000,
                        std::optional<Endpoint> display = {})
      : cluster(1, clusterConfig(timeoutMs)),
        env(withDisplay(masterConfig(cluster.GetConfig(), params, framesInFlight), display), "remote"),
        slave(cluster.Session(0)) {
    scene.AddGraph(test::VolumeGeometry("volume", 16, 16, 16, Box(-1, -1, -1, 1, 1, 1)));
    scene.GetCamera()->LookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
  }
  // The session's timeoutMs, which sets the heartbeats, is every process's.
  static Config clusterConfig(unsigned timeoutMs) {
    Config config = test::LoopbackConfig();
    config.server.timeoutMs = timeoutMs;
    return config;
  }
  static Config masterConfig(const Config& cluster, const Params& params, unsigned framesInFlight) {
    Config config = cluster;
    config.server.framesInFlight = framesInFlight;
    config.viewports = {ViewportConfig{"remote", {ProcessorConfig{"transmit", params, "test.cfg", 2}}, 0}};
    return config;
  }

  static Config withDisplay(Config config, std::optional<Endpoint> display) {
    config.server.display = display;
    return config;
  }

  // Runs the master's chain on frame `number` of the scene.
  void transmit(std::uint64_t number, std::vector<InputEvent> events = {}) {
    Frame frame{scene, env, env.Target()};
    frame.number = number;
    frame.events = std::move(events);
    env.GetViewport().Run(frame);
  }
  // The end of the run, and what transmit printed about it (when it ends well).
  std::string finish() {
    testing::internal::CaptureStdout();
    env.GetViewport().Finish();
    std::cout.flush();
    return testing::internal::GetCapturedStdout();
  }
  // rank 0's listening address as the master's errors name it.
  std::string rankZero() const { return "127.0.0.1:" + std::to_string(slave.Table().at(0).port) + " (slave)"; }
};

TEST(TransmitProcessor, sendsTheWholeSceneFirstThenOnlyWhatChanged) {
  Transmitting master;
  Scene replicaScene;
  SceneReplica replica(replicaScene);

  InputEvent key;
  key.key = 32;
  key.action = 1;
  master.transmit(0, {key});
  const net::Message first = master.slave.ReceiveFromUpstream();
  EXPECT_EQ(first.type, net::MessageType::SceneUpdate);
  EXPECT_EQ(first.frame, 0u);
  const FrameUpdate full = UnpackFrameUpdate(first);
  EXPECT_FALSE(full.verify);
  // The master's Display size, the session's frame size (LoopbackConfig: 8x4).
  EXPECT_EQ(full.size, (FrameSize{8, 4}));
  EXPECT_EQ(FrameSizeOf(first), (FrameSize{8, 4}));
  ASSERT_EQ(full.events.size(), 1u);
  EXPECT_EQ(full.events[0].key, 32);
  EXPECT_GT(full.scene.size(), kTextureBytes);  // the texture goes with the first frame
  replica.Apply(full.scene);
  EXPECT_TRUE(test::ScenesEqual(master.scene, replicaScene));
  master.slave.FinishFrame(0);

  master.scene.GetCamera()->LookAt({4, 2, 3}, {0, 0, 0}, {0, 1, 0});
  master.transmit(1);
  const FrameUpdate delta = UnpackFrameUpdate(master.slave.ReceiveFromUpstream());
  EXPECT_LT(delta.scene.size(), 200u);  // the camera only
  EXPECT_TRUE(delta.events.empty());
  replica.Apply(delta.scene);
  EXPECT_TRUE(test::ScenesEqual(master.scene, replicaScene));
  master.slave.FinishFrame(1);

  master.transmit(2);
  // Nothing changed: the header only.
  EXPECT_EQ(UnpackFrameUpdate(master.slave.ReceiveFromUpstream()).scene.size(), 6u);
  master.slave.FinishFrame(2);

  const std::string summary = master.finish();
  EXPECT_EQ(summary.rfind("transmit: 1 slaves; initial scene " + std::to_string(first.payload.size()) + " bytes (" +
                              std::to_string(kTextureBytes) + " of texture), sent in ",
                          0),
            0u)
      << summary;
  EXPECT_NE(summary.find(" bytes over 2 frames\n"), std::string::npos) << summary;
  EXPECT_EQ(master.slave.ReceiveFromUpstream().type, net::MessageType::Bye);
}

TEST(TransmitProcessor, waitsForTheAcknowledgementBeyondFramesInFlight) {
  Transmitting master(Params{}, 1, 300);
  master.slave.FinishFrame(0);  // acknowledged ahead: frame 0 need not wait
  master.transmit(0);
  EXPECT_EQ(master.slave.ReceiveFromUpstream().frame, 0u);
  // Server.timeoutMs + kReportMargin: a slave's report of a peer it waited
  // on comes first (ClusterSession.h). Errors of this link name rank 0.
  EXPECT_EQ(test::NetErrorOf([&] { master.transmit(1); }),
            "slave 0: " + master.rankZero() + ": receive timed out after 1050 ms");
}

TEST(TransmitProcessor, verifyComparesEveryReplicaWithTheMastersScene) {
  Transmitting master(Params{{"verify", "on"}});
  master.transmit(0);
  EXPECT_TRUE(UnpackFrameUpdate(master.slave.ReceiveFromUpstream()).verify);
  master.slave.SetReplicaHash(SceneHash(master.scene));
  master.slave.FinishFrame(0);
  master.scene.GetCamera()->LookAt({1, 2, 3}, {0, 0, 0}, {0, 1, 0});
  master.transmit(1);  // two in flight: waits for frame 0's report, which is right
  master.slave.ReceiveFromUpstream();
  master.slave.SetReplicaHash(12345);  // a replica that went wrong
  master.slave.FinishFrame(1);
  EXPECT_EQ(test::NetErrorOf([&] { master.env.GetViewport().Finish(); }),
            "frame 1: the replica of slave 0 differs from the master's scene");
}

TEST(TransmitProcessor, verifiedFramesAreCountedInTheSummary) {
  Transmitting master(Params{{"verify", "on"}});
  master.transmit(0);
  master.slave.ReceiveFromUpstream();
  master.slave.SetReplicaHash(SceneHash(master.scene));
  master.slave.FinishFrame(0);
  const std::string summary = master.finish();
  EXPECT_NE(summary.find("; 1 frames verified: every replica equals the master\n"), std::string::npos) << summary;
}

TEST(TransmitProcessor, anAcknowledgementOfAnotherFrameIsANetError) {
  Transmitting master;
  master.transmit(0);
  master.slave.ReceiveFromUpstream();
  master.slave.FinishFrame(5);
  EXPECT_EQ(test::NetErrorOf([&] { master.env.GetViewport().Finish(); }),
            master.rankZero() + ": expected FrameDone of frame 0, got FrameDone of frame 5");
}

TEST(TransmitProcessor, badVerifyValueIsAConfigError) {
  test::LoopbackCluster cluster(1, test::LoopbackConfig());
  const Config config = Transmitting::masterConfig(cluster.GetConfig(), {{"verify", "yes"}}, 2);
  EXPECT_EQ(test::ErrorOf<ConfigError>([&] { Environment env(config, "remote"); }),
            "test.cfg:2: transmit.verify: bad value \"yes\" (expected one of: on, off)");
  cluster.ConnectMaster();  // lets the slave's join end
}

// An in-process display server on the loopback cluster's token, its frames
// and performance log in a temporary folder, served on its own thread.
struct RunningDisplay {
  Config config;
  DisplayServer server;
  std::thread thread{[this] { server.Run(); }};

  explicit RunningDisplay(const Config& cluster) : config(displayConfig(cluster)), server(config, {}) {}
  ~RunningDisplay() {
    server.Stop();
    thread.join();
  }
  static Config displayConfig(Config config) {
    const std::string dir = test::TempDir("transmit-display");
    config.display.output = dir + "/frame_%04d.png";
    config.performance.enabled = true;
    config.performance.output = dir + "/perf-%s.csv";
    return config;
  }
  Endpoint Address() const { return Endpoint{"127.0.0.1", server.Port()}; }
  // A rank's whole 8x4 frame, as the one slave of the session.
  void deliver(net::Connection& rank, std::uint64_t frame) {
    const Region all{0, 0, 8, 4};
    rank.Send(PackDisplayTiles(
        DisplayPiece{0, 1, 8, 4, Image::Format::RGBA8, {Tile{all, test::Solid(8, 4, {200, 100, 50, 255}), Tile::kFinalLayer}}},
        frame));
  }
};

TEST(TransmitProcessor, displayInputReachesTheNextFrameAndItsLatencyIsMeasured) {
  RunningDisplay display(test::LoopbackConfig());
  Transmitting master(Params{}, 1, 3000, display.Address());
  const Config& config = master.cluster.GetConfig();
  auto rank = net::Connection::Connect(
      "127.0.0.1", display.server.Port(), net::Hello{net::kProtocolVersion, net::Role::Slave, config.server.token, "rank 0"},
      std::chrono::milliseconds(2000), 1u << 20);

  master.slave.FinishFrame(0);
  display.deliver(*rank, 0);
  master.transmit(0);  // its display ack says the display has the master

  InputEvent drag;
  drag.kind = InputEvent::Kind::MouseMove;
  drag.x = 12;
  drag.y = 34;
  drag.time = InputClock() - 0.25;  // taken a quarter second ago
  display.server.SendInput({drag});
  master.slave.FinishFrame(1);
  display.deliver(*rank, 1);  // after the input: the display sends it first
  master.transmit(1);

  const std::vector<InputEvent> queued = master.env.PollEvents();
  ASSERT_EQ(queued.size(), 1u);
  EXPECT_EQ(queued[0].kind, InputEvent::Kind::MouseMove);
  EXPECT_EQ(queued[0].x, 12.0);
  EXPECT_EQ(queued[0].y, 34.0);
  EXPECT_EQ(queued[0].time, drag.time);
  master.slave.FinishFrame(2);
  display.deliver(*rank, 2);
  master.transmit(2, queued);
  master.finish();

  // Frame 2 applied the drag: its latency runs from the drag to frame 2's present.
  master.slave.ReceiveFromUpstream();
  master.slave.ReceiveFromUpstream();
  const FrameUpdate third = UnpackFrameUpdate(master.slave.ReceiveFromUpstream());
  ASSERT_EQ(third.events.size(), 1u);
  EXPECT_EQ(third.events[0].time, drag.time);
  // The display presents frame 2 on its own thread, which the master's acks do not wait for.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (display.server.InputLatency().count == 0 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PerformanceMonitor::Latency latency = display.server.InputLatency();
  EXPECT_EQ(latency.count, 1u);
  EXPECT_GE(latency.medianMs, 250.0);
  EXPECT_LT(latency.medianMs, 250.0 + 30000.0);
}

}  // namespace
}  // namespace aura
