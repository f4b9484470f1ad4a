// sort_last on the two ranks of a loopback session: each crops its own copy
// of the scene and sets the session's visibility order.
#include <gtest/gtest.h>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Scene.h"
#include "aura/TransferFunction.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "support/LoopbackCluster.h"
#include "support/SceneSupport.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

Config sortLastConfig(const Config& cluster, const std::string& mode, const std::string& balance) {
  Config config = cluster;
  config.sortLast.mode = mode;
  config.sortLast.balance = balance;
  config.viewports = {ViewportConfig{"slave", {ProcessorConfig{"sort_last", {}, "test.cfg", 5}}, 0}};
  return config;
}

// Two slaves with a sort_last chain each; the test is the master.
struct TwoRanks {
  test::LoopbackCluster cluster{2, test::LoopbackConfig()};
  std::unique_ptr<net::Connection> master = cluster.ConnectMaster();
  std::unique_ptr<Environment> env[2];  // declared last: gone before the sessions they use

  explicit TwoRanks(const std::string& mode = "binaryswap", const std::string& balance = "off") {
    for (unsigned r = 0; r < 2; ++r)
      env[r] = std::make_unique<Environment>(sortLastConfig(cluster.GetConfig(), mode, balance), "slave",
                                             &cluster.Session(r));
  }
  void run(unsigned rank, Scene& scene) {
    Frame frame{scene, *env[rank], env[rank]->Target()};
    env[rank]->GetViewport().Run(frame);
  }
  const std::vector<unsigned>& visibility(unsigned rank) { return cluster.Session(rank).Visibility(); }
};

// An 8 x 4 x 4 volume over [-1, 1]^3: the k-d split halves the x axis.
struct VolumeScene {
  Scene scene;
  std::shared_ptr<Geometry> volume = test::VolumeGeometry("volume", 8, 4, 4, Box(-1, -1, -1, 1, 1, 1));
  explicit VolumeScene(const glm::vec3& eye) {
    scene.AddGraph(volume);
    scene.GetCamera()->LookAt(eye, {0, 0, 0}, {0, 1, 0});
  }
  const Texture& texture() const { return *volume->GetAppearance()->Textures().at(0); }
};

TEST(SortLastProcessor, cropsTheVolumeToTheRanksBrickWithAGhostLayer) {
  TwoRanks ranks;
  const Box expected[2] = {Box(-1, -1, -1, 0, 1, 1), Box(0, -1, -1, 1, 1, 1)};
  for (unsigned r = 0; r < 2; ++r) {
    SCOPED_TRACE("rank " + std::to_string(r));
    VolumeScene v({0, 0, 5});
    const std::uint64_t wholeId = v.texture().Id();
    ranks.run(r, v.scene);
    EXPECT_EQ(test::CubeOf(*v.volume).GetBox(), expected[r]);
    // Voxels [0, 4) or [4, 8) of x, and GhostVoxels() = 3 more on the inner
    // face at sampling 1.
    EXPECT_EQ(v.texture().Size(), glm::uvec3(7, 4, 4));
    EXPECT_EQ(v.texture().Id(), wholeId);
    ranks.run(r, v.scene);  // every frame: a brick is never cut again
    EXPECT_EQ(test::CubeOf(*v.volume).GetBox(), expected[r]);
    EXPECT_EQ(v.texture().Size(), glm::uvec3(7, 4, 4));
  }
}

// <SortLast balance="voxels">: the cut moves to where the transfer function
// shows the volume (values above 30/255: mostly high x); off keeps it halfway.
TEST(SortLastProcessor, balanceVoxelsCutsWhereTheTransferFunctionShows) {
  float cut[2] = {0.0f, 0.0f};
  for (const std::string balance : {"off", "voxels"}) {
    TwoRanks ranks("binaryswap", balance);
    Box boxes[2];
    for (unsigned r = 0; r < 2; ++r) {
      Scene scene;
      auto volume = test::VolumeGeometry("volume", 32, 4, 4, Box(-1, -1, -1, 1, 1, 1));
      volume->GetAppearance()->SetTransferFunction(std::make_shared<TransferFunction>(
          std::vector<TransferFunction::Point>{{0.0f, {1, 1, 1, 0}}, {30.0f / 255, {1, 1, 1, 0}}, {1.0f, {1, 1, 1, 1}}},
          true));
      scene.AddGraph(volume);
      ranks.run(r, scene);
      boxes[r] = test::CubeOf(*volume).GetBox();
    }
    EXPECT_EQ(boxes[0].max.x, boxes[1].min.x) << balance;
    cut[balance == "voxels"] = boxes[0].max.x;
  }
  EXPECT_EQ(cut[0], 0.0f);
  EXPECT_GT(cut[1], 0.2f);
}

TEST(SortLastProcessor, setsTheBackToFrontOrderOfTheBricksFromTheCamera) {
  TwoRanks ranks;
  struct Case {
    glm::vec3 eye;
    std::vector<unsigned> order;
  };
  for (const Case& c : {Case{{5, 0, 0}, {0, 1}}, Case{{-5, 0, 0}, {1, 0}}, Case{{-5, 1, 2}, {1, 0}}}) {
    for (unsigned r = 0; r < 2; ++r) {
      VolumeScene v(c.eye);
      ranks.run(r, v.scene);
      EXPECT_EQ(ranks.visibility(r), c.order) << "rank " << r << ", eye x " << c.eye.x;
    }
  }
}

TEST(SortLastProcessor, aSceneWithoutVolumesKeepsEveryMeshAndTheRankOrder) {
  TwoRanks ranks;
  Scene scene;
  auto mesh = std::make_shared<Geometry>("box");
  mesh->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(-1, -1, -1, 1, 1, 1))));
  scene.AddGraph(mesh);
  scene.GetCamera()->LookAt({-5, 0, 0}, {0, 0, 0}, {0, 1, 0});
  ranks.run(1, scene);
  EXPECT_EQ(ranks.visibility(1), (std::vector<unsigned>{0, 1}));
  EXPECT_EQ(static_cast<const Mesh&>(*mesh->Shapes().at(0)).Positions(),
            Mesh::MakeBox(Box(-1, -1, -1, 1, 1, 1)).Positions());
}

TEST(SortLastProcessor, stencilModeDealsTheMeshesOutToTheRanks) {
  TwoRanks ranks("stencil");
  for (unsigned r = 0; r < 2; ++r) {
    Scene scene;
    std::shared_ptr<Geometry> meshes[2];
    for (auto& m : meshes) {
      m = std::make_shared<Geometry>("box");
      m->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(-1, -1, -1, 1, 1, 1))));
      scene.AddGraph(m);
    }
    ranks.run(r, scene);
    EXPECT_EQ(ranks.visibility(r), (std::vector<unsigned>{0, 1}));
    for (unsigned i = 0; i < 2; ++i)  // geometry i is drawn by rank i only
      EXPECT_EQ(static_cast<const Mesh&>(*meshes[i]->Shapes().at(0)).Positions().empty(), i != r)
          << "rank " << r << ", geometry " << i;
  }
}

TEST(SortLastProcessor, stencilModeRejectsAVolume) {
  TwoRanks ranks("stencil");
  VolumeScene v({0, 0, 5});
  EXPECT_EQ(test::ErrorOf<RenderError>([&] { ranks.run(0, v.scene); }),
            "sort_last: SortLast mode \"stencil\" composites opaque meshes by depth; geometry 'volume' (id " +
                std::to_string(v.volume->Id()) +
                ") is a volume, which needs a blending mode (normal, binaryswap, directsend, pipeline)");
}

TEST(SortLastProcessor, outsideASlaveChainIsAConfigError) {
  Config config = test::LoopbackConfig();
  config.viewports = {ViewportConfig{"default", {ProcessorConfig{"sort_last", {}, "test.cfg", 5}}, 0}};
  EXPECT_EQ(test::ErrorOf<ConfigError>([&] { Environment env(config, "default"); }),
            "test.cfg:5: sort_last.name: bad value \"sort_last\" (expected a slave chain: sort_last runs only "
            "in aura-slave)");
}

}  // namespace
}  // namespace aura
