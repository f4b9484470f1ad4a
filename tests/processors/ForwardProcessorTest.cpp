// forward on loopback sessions of three slaves: the test is the master, and
// the children's sessions show what reached them.
#include <gtest/gtest.h>

#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Scene.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "core/cluster/FramePackets.h"
#include "core/cluster/SceneCodec.h"
#include "support/EveryFieldScene.h"
#include "support/LoopbackCluster.h"
#include "support/SceneEquality.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

Config threeSlaves(const std::string& forward) {
  Config config = test::LoopbackConfig();
  config.server.forward = forward;
  return config;
}

// A slave chain of receive, then forward.
Config relayConfig(const Config& cluster) {
  Config config = cluster;
  config.viewports = {ViewportConfig{
      "slave", {ProcessorConfig{"receive", {}, "test.cfg", 3}, ProcessorConfig{"forward", {}, "test.cfg", 4}}, 0}};
  return config;
}

net::Message sceneUpdate(std::uint64_t frame, const Scene& scene = test::EveryFieldScene().scene) {
  FrameUpdate update;
  update.verify = true;
  update.size = {test::LoopbackConfig().display.width, test::LoopbackConfig().display.height};
  update.scene = SceneEncoder().Encode(scene);
  return PackFrameUpdate(update, frame);
}

void expectSameMessage(const net::Message& got, const net::Message& sent) {
  EXPECT_EQ(got.type, sent.type);
  EXPECT_EQ(got.frame, sent.frame);
  EXPECT_EQ(got.payload, sent.payload);
}

TEST(ForwardProcessor, passesTheMastersUpdateUnchangedToEveryChildOfTheTree) {
  test::LoopbackCluster cluster(3, threeSlaves("tree"));  // rank 0's children: 1 and 2
  const auto link = cluster.ConnectMaster();
  Environment env(relayConfig(cluster.GetConfig()), "slave", &cluster.Session(0));
  const net::Message sent = sceneUpdate(3);
  link->Send(sent);
  Scene replica;
  Frame frame{replica, env, env.Target()};
  env.GetViewport().Run(frame);
  for (unsigned child : {1u, 2u}) {
    SCOPED_TRACE("rank " + std::to_string(child));
    expectSameMessage(cluster.Session(child).ReceiveFromUpstream(), sent);
  }
}

TEST(ForwardProcessor, aChainPassesTheUpdateOnRankByRank) {
  test::LoopbackCluster cluster(3, threeSlaves("chain"));  // 0 -> 1 -> 2
  const auto link = cluster.ConnectMaster();
  Environment first(relayConfig(cluster.GetConfig()), "slave", &cluster.Session(0));
  Environment second(relayConfig(cluster.GetConfig()), "slave", &cluster.Session(1));
  const test::EveryFieldScene master;
  const net::Message sent = sceneUpdate(0, master.scene);
  link->Send(sent);
  Scene replica0, replica1;
  Frame frame0{replica0, first, first.Target()};
  first.GetViewport().Run(frame0);
  Frame frame1{replica1, second, second.Target()};
  second.GetViewport().Run(frame1);  // received from rank 0, and passed on
  EXPECT_TRUE(test::ScenesEqual(master.scene, replica0));
  EXPECT_TRUE(test::ScenesEqual(master.scene, replica1));
  expectSameMessage(cluster.Session(2).ReceiveFromUpstream(), sent);
}

TEST(ForwardProcessor, finishPassesTheByeDownTheTree) {
  test::LoopbackCluster cluster(3, threeSlaves("tree"));
  const auto link = cluster.ConnectMaster();
  Environment env(relayConfig(cluster.GetConfig()), "slave", &cluster.Session(0));
  link->Close();
  Scene replica;
  Frame frame{replica, env, env.Target()};
  env.GetViewport().Run(frame);
  ASSERT_TRUE(frame.endSession);
  env.GetViewport().Finish();
  for (unsigned child : {1u, 2u})
    EXPECT_EQ(cluster.Session(child).ReceiveFromUpstream().type, net::MessageType::Bye) << "rank " << child;
}

TEST(ForwardProcessor, outsideASlaveChainIsAConfigError) {
  Config config = test::LoopbackConfig();
  config.viewports = {ViewportConfig{"default", {ProcessorConfig{"forward", {}, "test.cfg", 9}}, 0}};
  EXPECT_EQ(test::ErrorOf<ConfigError>([&] { Environment env(config, "default"); }),
            "test.cfg:9: forward.name: bad value \"forward\" (expected a slave chain: forward runs only in "
            "aura-slave)");
}

}  // namespace
}  // namespace aura
