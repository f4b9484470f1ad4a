#include <gtest/gtest.h>

#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Transform.h"
#include "core/cluster/SceneCodec.h"

namespace aura {
namespace {

// A scene with every node and shape type.
struct Fixture {
  Scene scene;
  std::shared_ptr<Transform> spin = std::make_shared<Transform>("spin");
  std::shared_ptr<Geometry> volume = std::make_shared<Geometry>("volume");
  std::shared_ptr<Geometry> mesh = std::make_shared<Geometry>("mesh");
  std::shared_ptr<Light> light = std::make_shared<Light>("light");
  std::shared_ptr<Graph> group = std::make_shared<Graph>("group");
  std::shared_ptr<Texture> texture = std::make_shared<Texture>(Texture::Format::R16, 16, 8, 4);

  Fixture() {
    for (unsigned z = 0; z < 4; ++z)
      for (unsigned y = 0; y < 8; ++y)
        for (unsigned x = 0; x < 16; ++x) texture->Pixel(Color(float(x * y + z) / 200.0f), x, y, z);
    texture->SetSpacing({0.5f, 0.5f, 2.0f});
    texture->SetValueRange({-1024.0f, 3071.0f});
    auto cube = std::make_shared<VolumeCube>(Box(-1, -0.5f, -0.5f, 1, 0.5f, 0.5f));
    cube->SetTextureBox(Box(0.1f, 0, 0, 0.9f, 1, 1));
    cube->SetSampleDistance(0.01f);
    cube->SetVoxelSpacing(0.125f);
    volume->AddShape(cube);
    volume->SetAppearance(std::make_shared<Appearance>());
    volume->GetAppearance()->AddTexture(texture);
    auto tf = std::make_shared<TransferFunction>(TransferFunctionPreset("ct-bone"));
    tf->SetOpacityUnit(0.75f);
    volume->GetAppearance()->SetTransferFunction(tf);
    mesh->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(-0.2f, -0.2f, -0.2f, 0.2f, 0.2f, 0.2f))));
    auto look = std::make_shared<Appearance>();
    look->SetBlending(Appearance::Blending::None);
    look->SetMaterial(Material{{1, 0, 0, 1}, {1, 1, 1, 1}, 8.0f});
    mesh->SetAppearance(look);
    light->SetPosition({1, 2, 3, 0});
    spin->Rotate(0.3f, {0, 1, 0});
    spin->AddChild(volume);
    group->AddChild(mesh);
    group->AddChild(light);
    scene.AddGraph(spin);
    scene.AddGraph(group);
    scene.GetCamera()->LookAt({0, 1, 5}, {0, 0, 0}, {0, 1, 0});
    scene.GetCamera()->SetOrthographic(3.0f, -2.0f, 20.0f);
  }
};

TEST(SceneCodec, fullSceneRoundTripsToAnEqualScene) {
  Fixture f;
  SceneEncoder encoder;
  SceneUpdateStats stats;
  const auto bytes = encoder.Encode(f.scene, &stats);
  EXPECT_EQ(stats.textureBytes, f.texture->Data().size());

  Scene replica;
  SceneReplica(replica).Apply(bytes);
  EXPECT_EQ(SceneHash(replica), SceneHash(f.scene));
  EXPECT_EQ(replica.Id(), f.scene.Id());
  EXPECT_EQ(replica.GetCamera()->Id(), f.scene.GetCamera()->Id());
  EXPECT_EQ(replica.GetCamera()->GetProjection(), Camera::Projection::Orthographic);
  auto geo = std::dynamic_pointer_cast<Geometry>(replica.FindNode(f.volume->Id()));
  ASSERT_NE(geo, nullptr);
  EXPECT_EQ(geo->Name(), "volume");
  EXPECT_EQ(geo->Parent()->Id(), f.spin->Id());
  const auto& tex = *geo->GetAppearance()->Textures().at(0);
  EXPECT_EQ(tex.Id(), f.texture->Id());
  EXPECT_EQ(tex.Data(), f.texture->Data());
  EXPECT_EQ(tex.Spacing(), f.texture->Spacing());
  EXPECT_EQ(*geo->GetAppearance()->GetTransferFunction(), *f.volume->GetAppearance()->GetTransferFunction());
  // Sampling replicates, so every slave samples as the master asked.
  EXPECT_EQ(geo->GetAppearance()->GetTransferFunction()->OpacityUnit(), 0.75f);
  const auto& cube = static_cast<const VolumeCube&>(*geo->Shapes().at(0));
  EXPECT_EQ(cube.SampleDistance(), 0.01f);
  EXPECT_EQ(cube.VoxelSpacing(), 0.125f);
  EXPECT_EQ(cube.TextureBox(), Box(0.1f, 0, 0, 0.9f, 1, 1));
}

TEST(SceneCodec, hashSeesEveryKindOfChange) {
  Fixture f;
  const auto h0 = SceneHash(f.scene);
  f.light->SetAmbient(0.5f);
  const auto h1 = SceneHash(f.scene);
  EXPECT_NE(h1, h0);
  f.texture->Pixel(Color(1.0f), 3, 3, 3);
  const auto h2 = SceneHash(f.scene);
  EXPECT_NE(h2, h1);
  f.spin->AddChild(f.light);
  EXPECT_NE(SceneHash(f.scene), h2);
}

TEST(SceneCodec, unchangedSceneGivesAnEmptyDelta) {
  Fixture f;
  SceneEncoder encoder;
  encoder.Encode(f.scene);
  SceneUpdateStats stats;
  const auto delta = encoder.Encode(f.scene, &stats);
  EXPECT_EQ(stats.records, 0u);
  EXPECT_EQ(delta.size(), 6u);  // magic and version only
}

TEST(SceneCodec, cameraDeltaIsSmallAndSendsNoTexture) {
  Fixture f;
  SceneEncoder encoder;
  Scene replica;
  SceneReplica r(replica);
  r.Apply(encoder.Encode(f.scene));
  f.scene.GetCamera()->LookAt({3, 1, 4}, {0, 0, 0}, {0, 1, 0});
  SceneUpdateStats stats;
  const auto delta = encoder.Encode(f.scene, &stats);
  EXPECT_EQ(stats.records, 1u);
  EXPECT_EQ(stats.textureBytes, 0u);
  EXPECT_LT(delta.size(), 120u);
  r.Apply(delta);
  EXPECT_EQ(SceneHash(replica), SceneHash(f.scene));
  EXPECT_EQ(replica.GetCamera()->Eye(), glm::vec3(3, 1, 4));
}

TEST(SceneCodec, deltasReproduceEveryKindOfEdit) {
  Fixture f;
  SceneEncoder encoder;
  Scene replica;
  SceneReplica r(replica);
  r.Apply(encoder.Encode(f.scene));

  // transform, transfer function, appearance, add, remove, reparent, texture voxels
  f.spin->Rotate(0.1f, {1, 0, 0});
  f.volume->GetAppearance()->SetTransferFunction(
      std::make_shared<TransferFunction>(TransferFunctionPreset("ct-skin")));
  f.mesh->GetAppearance()->SetMaterial(Material{{0, 1, 0, 1}, {0, 0, 0, 1}, 2.0f});
  auto extra = std::make_shared<Transform>("extra");
  extra->Translate({0, 0, 1});
  auto extraMesh = std::make_shared<Geometry>("extra-mesh");
  extraMesh->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box())));
  extra->AddChild(extraMesh);
  f.scene.AddGraph(extra);
  f.group->RemoveChild(*f.light);
  f.spin->AddChild(f.mesh);  // reparent
  f.texture->Pixel(Color(0.75f), 1, 2, 3);

  SceneUpdateStats stats;
  r.Apply(encoder.Encode(f.scene, &stats));
  EXPECT_EQ(stats.textureBytes, f.texture->Data().size());  // re-sent because its revision changed
  EXPECT_EQ(SceneHash(replica), SceneHash(f.scene));
  EXPECT_EQ(replica.FindNode(f.light->Id()), nullptr);
  ASSERT_NE(replica.FindNode(extraMesh->Id()), nullptr);
  EXPECT_EQ(replica.FindNode(f.mesh->Id())->Parent()->Id(), f.spin->Id());
}

TEST(SceneCodec, deltaNamingAnUnknownNodeIsRejected) {
  Fixture a;
  Fixture b;
  SceneEncoder encA, encB;
  Scene replica;
  SceneReplica r(replica);
  r.Apply(encA.Encode(a.scene));
  encB.Encode(b.scene);
  b.spin->Rotate(0.2f, {0, 0, 1});
  try {
    r.Apply(encB.Encode(b.scene));  // an update of b's transform, which the replica never saw
    FAIL() << "expected DecodeError";
  } catch (const DecodeError& e) {
    EXPECT_EQ(std::string(e.what()), "scene update: update names unknown node " + std::to_string(b.spin->Id()));
  }
}

TEST(SceneCodec, truncatedAndForeignBytesAreRejected) {
  Fixture f;
  SceneEncoder encoder;
  auto bytes = encoder.Encode(f.scene);
  Scene replica;
  bytes.resize(bytes.size() / 2);  // inside the texture record, which comes first
  try {
    SceneReplica(replica).Apply(bytes);
    FAIL() << "expected DecodeError";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  const std::vector<std::byte> junk(16, std::byte{0x5a});
  Scene other;
  try {
    SceneReplica(other).Apply(junk);
    FAIL() << "expected DecodeError";
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(), "scene update: bad magic (not a scene update)");
  }
}

}  // namespace
}  // namespace aura
