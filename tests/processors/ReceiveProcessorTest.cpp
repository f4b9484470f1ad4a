// receive on a one-slave loopback session: the test is the master and sends
// the frame updates itself.
#include <gtest/gtest.h>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Scene.h"
#include "aura/Transform.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "core/cluster/FramePackets.h"
#include "core/cluster/SceneCodec.h"
#include "support/EveryFieldScene.h"
#include "support/LoopbackCluster.h"
#include "support/SceneEquality.h"
#include "support/SceneSupport.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

Config slaveConfig(const Config& cluster) {
  Config config = cluster;
  config.viewports = {ViewportConfig{"slave", {ProcessorConfig{"receive", {}, "test.cfg", 3}}, 0}};
  return config;
}

// A one-slave session whose slave chain is `receive`; the test holds the
// master's link to it.
struct ReceivingSlave {
  test::LoopbackCluster cluster{1, test::LoopbackConfig()};
  std::unique_ptr<net::Connection> link = cluster.ConnectMaster();
  ClusterSession& session = cluster.Session(0);
  Scene replica;  // outlives the chain, which applies the updates to it
  Environment env{slaveConfig(cluster.GetConfig()), "slave", &session};

  // One frame of the chain on the replica.
  Frame run(std::uint64_t number = 0) {
    Frame frame{replica, env, env.Target()};
    frame.number = number;
    env.GetViewport().Run(frame);
    return frame;
  }
};

FrameSize slaveSize() { return {test::LoopbackConfig().display.width, test::LoopbackConfig().display.height}; }

// What a master sends for frame `frame` of scene: the records since the
// encoder's last Encode().
void sendFrame(net::Connection& link, SceneEncoder& encoder, const Scene& scene, std::uint64_t frame,
               FrameSize size = slaveSize(), bool verify = false, std::vector<InputEvent> events = {}) {
  FrameUpdate update;
  update.verify = verify;
  update.size = size;
  update.events = std::move(events);
  update.scene = encoder.Encode(scene);
  link.Send(PackFrameUpdate(update, frame));
}

// The master's side: a scene and the encoder that remembers what was sent.
struct Master {
  Scene scene;
  std::shared_ptr<Transform> spin = std::make_shared<Transform>("spin");
  SceneEncoder encoder;
  FrameSize size = slaveSize();

  Master() {
    spin->AddChild(test::VolumeGeometry("volume", 6, 5, 4, Box(-1, -1, -1, 1, 1, 1)));
    scene.AddGraph(spin);
    scene.GetCamera()->LookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
  }
  void send(net::Connection& link, std::uint64_t frame, bool verify = false, std::vector<InputEvent> events = {}) {
    sendFrame(link, encoder, scene, frame, size, verify, std::move(events));
  }
};

TEST(ReceiveProcessor, appliesTheFullSceneThenTheDeltasToTheReplica) {
  ReceivingSlave slave;
  Master master;
  master.send(*slave.link, 0);
  EXPECT_FALSE(slave.run().endSession);
  EXPECT_TRUE(test::ScenesEqual(master.scene, slave.replica));
  ASSERT_EQ(slave.replica.Children().size(), 1u);
  EXPECT_EQ(slave.replica.Children()[0]->Id(), master.spin->Id());  // the master's ids

  master.spin->Rotate(0.5f, {0, 1, 0});
  master.scene.GetCamera()->LookAt({3, 1, 4}, {0, 0, 0}, {0, 1, 0});
  EXPECT_FALSE(test::SceneDifferences(master.scene, slave.replica).empty());
  master.send(*slave.link, 1);
  slave.run();
  EXPECT_TRUE(test::ScenesEqual(master.scene, slave.replica));
}

// Every field of the public scene API, whole and then in a delta after each
// setter (support/EveryFieldScene.h), reaches the replica over the socket.
TEST(ReceiveProcessor, everyFieldReachesTheReplicaWholeAndInDeltas) {
  ReceivingSlave slave;
  test::EveryFieldScene master;
  SceneEncoder encoder;
  sendFrame(*slave.link, encoder, master.scene, 0);
  slave.run(0);
  EXPECT_TRUE(test::ScenesEqual(master.scene, slave.replica));
  std::uint64_t frame = 0;
  for (const auto& change : test::SceneChanges()) {
    SCOPED_TRACE(change.setter);
    change.apply(master);
    sendFrame(*slave.link, encoder, master.scene, ++frame);
    EXPECT_FALSE(slave.run(frame).endSession);
    EXPECT_TRUE(test::ScenesEqual(master.scene, slave.replica));
  }
}

TEST(ReceiveProcessor, theFrameGetsTheMastersNumberAndInputEvents) {
  ReceivingSlave slave;
  Master master;
  InputEvent key;
  key.kind = InputEvent::Kind::Key;
  key.key = 65;
  key.action = 1;
  InputEvent move;
  move.kind = InputEvent::Kind::MouseMove;
  move.x = 12.5;
  move.y = 3.0;
  master.send(*slave.link, 7, false, {key, move});
  const Frame frame = slave.run();
  EXPECT_EQ(frame.number, 7u);
  ASSERT_EQ(frame.events.size(), 2u);
  EXPECT_EQ(frame.events[0].kind, InputEvent::Kind::Key);
  EXPECT_EQ(frame.events[0].key, 65);
  EXPECT_EQ(frame.events[0].action, 1);
  EXPECT_EQ(frame.events[1].kind, InputEvent::Kind::MouseMove);
  EXPECT_EQ(frame.events[1].x, 12.5);
  EXPECT_EQ(frame.events[1].y, 3.0);
}

TEST(ReceiveProcessor, aVerifyingUpdateReportsTheReplicaHashUpstream) {
  ReceivingSlave slave;
  Master master;
  for (const bool verify : {true, false}) {
    const std::uint64_t number = verify ? 0 : 1;
    master.send(*slave.link, number, verify);
    slave.session.FinishFrame(slave.run().number);
    const net::Message done = slave.link->Receive();
    EXPECT_EQ(done.type, net::MessageType::FrameDone);
    EXPECT_EQ(done.frame, number);
    const std::vector<ReplicaReport> reports = UnpackFrameDone(done);
    ASSERT_EQ(reports.size(), 1u);
    EXPECT_EQ(reports[0].rank, 0u);
    EXPECT_EQ(reports[0].sceneHash, verify ? SceneHash(master.scene) : 0u) << "verify " << verify;
  }
}

TEST(ReceiveProcessor, theMastersByeEndsTheSession) {
  ReceivingSlave slave;
  slave.link->Close();  // sends the Bye
  const Frame frame = slave.run(41);
  EXPECT_TRUE(frame.endSession);
  EXPECT_EQ(frame.number, 41u);
  EXPECT_TRUE(slave.replica.Children().empty());
}

TEST(ReceiveProcessor, aCorruptSceneUpdateIsADecodeError) {
  ReceivingSlave slave;
  FrameUpdate update;
  update.size = Master().size;
  update.scene = {std::byte{0xff}, std::byte{0x01}, std::byte{0x02}};
  slave.link->Send(PackFrameUpdate(update, 0));
  EXPECT_THROW(slave.run(), DecodeError);
}

TEST(ReceiveProcessor, aMasterFrameSizeOtherThanTheSlavesIsAnErrorNamingBoth) {
  ReceivingSlave slave;
  Master master;
  master.size = {16, 4};
  master.send(*slave.link, 0);
  try {
    slave.run();
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_STREQ(e.what(), "the master's frames are 16x4, this slave renders 8x4 (the frame size is fixed for the session)");
  }
}

TEST(ReceiveProcessor, aSceneUpdateWithoutAFrameSizeIsADecodeError) {
  ReceivingSlave slave;
  Master master;
  master.size = {0, 4};
  master.send(*slave.link, 0);
  EXPECT_THROW(slave.run(), DecodeError);
}

TEST(ReceiveProcessor, outsideASlaveChainIsAConfigError) {
  Config config = test::LoopbackConfig();
  config.viewports = {ViewportConfig{"default", {ProcessorConfig{"receive", {}, "test.cfg", 3}}, 0}};
  EXPECT_EQ(test::ErrorOf<ConfigError>([&] { Environment env(config, "default"); }),
            "test.cfg:3: receive.name: bad value \"receive\" (expected a slave chain: receive runs only in "
            "aura-slave)");
}

TEST(ReceiveProcessor, takesNoParameters) {
  test::LoopbackCluster cluster(1, test::LoopbackConfig());
  const auto link = cluster.ConnectMaster();
  Config config = slaveConfig(cluster.GetConfig());
  config.viewports[0].processors[0].params = {{"timeout", "5"}};
  EXPECT_EQ(test::ErrorOf<ConfigError>([&] { Environment env(config, "slave", &cluster.Session(0)); }),
            "test.cfg:3: receive.timeout: unknown parameter (receive takes no parameters)");
}

}  // namespace
}  // namespace aura
