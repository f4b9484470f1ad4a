#include <gtest/gtest.h>

#include <memory>

#include "aura/Appearance.h"
#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Shape.h"
#include "aura/Texture.h"
#include "aura/Transform.h"
#include "core/gl/GpuCache.h"
#include "core/gl/RenderContext.h"
#include "core/gl/SceneItems.h"
#include "core/gl/View.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

std::shared_ptr<Geometry> volumeAt(float z, const std::shared_ptr<Texture>& texture) {
  auto geometry = std::make_shared<Geometry>("volume");
  geometry->AddShape(std::make_shared<VolumeCube>(Box(-0.5f, -0.5f, z - 0.5f, 0.5f, 0.5f, z + 0.5f)));
  geometry->SetAppearance(std::make_shared<Appearance>());
  geometry->GetAppearance()->AddTexture(texture);
  return geometry;
}

struct SceneItemsTest : ::testing::Test {
  std::unique_ptr<RenderContext> context = test::HeadlessContext();
  GpuCache cache{context->gl()};
  SceneItems items;
  Scene scene;

  View collect() {
    const View view = MakeView(*scene.GetCamera(), 8, 8);
    items.Collect(scene, view, cache, Config::Renderer{});
    return view;
  }
};

TEST_F(SceneItemsTest, volumesComeBackToFrontWithTheirTextures) {
  scene.GetCamera()->LookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
  auto texture = std::make_shared<Texture>(Texture::Format::R8, 2, 2, 2);
  for (float z : {2.0f, -3.0f, 0.0f}) scene.AddGraph(volumeAt(z, texture));
  collect();
  ASSERT_EQ(items.Volumes().size(), 3u);
  const float expected[] = {-3.0f, 0.0f, 2.0f};
  for (std::size_t i = 0; i < 3; ++i) {
    const VolumeItem& item = items.Volumes()[i];
    EXPECT_EQ(item.cube->GetBox().Center().z, expected[i]) << i;
    EXPECT_EQ(item.texture, texture.get());
    EXPECT_EQ(item.textureId, items.Volumes()[0].textureId);  // one texture, one upload
    EXPECT_NE(item.transferId, 0u);
    EXPECT_NE(item.transfer, nullptr);  // the default grayscale
  }
  EXPECT_TRUE(items.Meshes().empty());
}

TEST_F(SceneItemsTest, withoutLightsAWhiteHeadlightShinesAlongTheView) {
  scene.GetCamera()->LookAt({0, 3, 4}, {0, 0, 0}, {0, 1, 0});
  const View view = collect();
  const LightList& lights = items.Lights();
  ASSERT_EQ(lights.count, 1);
  EXPECT_EQ(lights.positions[0], glm::vec4(-view.direction, 0.0f));
  EXPECT_EQ(lights.colors[0], glm::vec3(1.0f));
  EXPECT_EQ(lights.ambients[0], 0.2f);
}

TEST_F(SceneItemsTest, sceneLightsArePlacedInTheWorldUpToTheShadersLimit) {
  auto moved = std::make_shared<Transform>("moved");
  moved->Translate({1, 2, 3});
  scene.AddGraph(moved);
  for (unsigned i = 0; i < LightList::kMaxLights + 2; ++i) {
    auto light = std::make_shared<Light>("light");
    light->SetPosition({float(i), 0, 0, 1});
    light->SetColor(Color(0.5f, 0.25f, float(i) / 16, 1.0f));
    light->SetAmbient(0.01f * float(i));
    moved->AddChild(light);
  }
  collect();
  const LightList& lights = items.Lights();
  ASSERT_EQ(lights.count, GLint(LightList::kMaxLights));
  for (unsigned i = 0; i < LightList::kMaxLights; ++i) {
    EXPECT_EQ(lights.positions[i], glm::vec4(float(i) + 1, 2, 3, 1)) << i;
    EXPECT_EQ(lights.colors[i], glm::vec3(0.5f, 0.25f, float(i) / 16)) << i;
    EXPECT_EQ(lights.ambients[i], 0.01f * float(i)) << i;
  }
}

TEST_F(SceneItemsTest, meshesKeepTheirMaterialAndVolumesNeedA3dTexture) {
  auto box = std::make_shared<Geometry>("box");
  box->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(-0.1f, -0.1f, -0.1f, 0.1f, 0.1f, 0.1f))));
  box->SetAppearance(std::make_shared<Appearance>());
  Material material;
  material.shininess = 3.0f;
  box->GetAppearance()->SetMaterial(material);
  scene.AddGraph(box);
  auto bare = std::make_shared<Geometry>("bare");  // no Appearance: default Material
  bare->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(0.2f, 0.2f, 0.2f, 0.3f, 0.3f, 0.3f))));
  scene.AddGraph(bare);
  scene.AddGraph(volumeAt(0.0f, std::make_shared<Texture>(Texture::Format::R8, 4, 4)));  // 2D: skipped
  collect();
  ASSERT_EQ(items.Meshes().size(), 2u);
  EXPECT_EQ(items.Meshes()[0].material.shininess, 3.0f);
  EXPECT_EQ(items.Meshes()[1].material.shininess, Material{}.shininess);
  EXPECT_TRUE(items.Volumes().empty());
}

}  // namespace
}  // namespace aura
