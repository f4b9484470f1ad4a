#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <set>

#include "aura/Camera.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Transform.h"

namespace aura {
namespace {

TEST(SceneGraph, idsAreUniqueAndNonZero) {
  std::set<NodeId> ids;
  for (int i = 0; i < 100; ++i) {
    auto g = std::make_shared<Graph>();
    EXPECT_NE(g->Id(), 0u);
    ids.insert(g->Id());
  }
  EXPECT_EQ(ids.size(), 100u);
}

TEST(SceneGraph, assignedIdIsKeptAndNotReissued) {
  auto replica = std::make_shared<Graph>("replica");
  const NodeId big = replica->Id() + 1000;
  replica->AssignId(big);
  EXPECT_EQ(replica->Id(), big);
  auto next = std::make_shared<Graph>();
  EXPECT_GT(next->Id(), big);
}

TEST(SceneGraph, buildAndFindByIdThroughTheTree) {
  Scene scene;
  auto group = std::make_shared<Graph>("group");
  auto t = std::make_shared<Transform>("t");
  auto geo = std::make_shared<Geometry>("geo");
  t->AddChild(geo);
  group->AddChild(t);
  scene.AddGraph(group);
  EXPECT_EQ(scene.FindNode(geo->Id()), geo);
  EXPECT_EQ(scene.FindNode(scene.GetCamera()->Id()), scene.GetCamera());
  EXPECT_EQ(scene.FindNode(999999999), nullptr);
  EXPECT_EQ(geo->Parent(), t.get());
  EXPECT_EQ(t->Parent(), group.get());
  EXPECT_EQ(group->Parent(), &scene);
  EXPECT_TRUE(scene.IsAncestorOf(*geo));
  EXPECT_FALSE(geo->IsAncestorOf(scene));
}

TEST(SceneGraph, addingAChildWithAParentReparentsIt) {
  auto a = std::make_shared<Graph>("a");
  auto b = std::make_shared<Graph>("b");
  auto leaf = std::make_shared<Geometry>("leaf");
  a->AddChild(leaf);
  b->AddChild(leaf);
  EXPECT_TRUE(a->Children().empty());
  ASSERT_EQ(b->Children().size(), 1u);
  EXPECT_EQ(leaf->Parent(), b.get());
}

TEST(SceneGraph, reparentingUnderDescendantIsRejected) {
  auto a = std::make_shared<Graph>("a");
  auto b = std::make_shared<Graph>("b");
  a->AddChild(b);
  try {
    b->AddChild(a);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::Graph::AddChild(): node would become its own ancestor");
  }
  EXPECT_THROW(a->AddChild(a), UsageError);
  EXPECT_THROW(a->AddChild(nullptr), UsageError);
}

TEST(SceneGraph, removeChildDetaches) {
  auto a = std::make_shared<Graph>("a");
  auto leaf = std::make_shared<Light>("light");
  a->AddChild(leaf);
  EXPECT_EQ(a->RemoveChild(*leaf), leaf);
  EXPECT_EQ(leaf->Parent(), nullptr);
  EXPECT_EQ(a->RemoveChild(*leaf), nullptr);
}

TEST(SceneGraph, traverseComposesTransformsInOrder) {
  Scene scene;
  auto outer = std::make_shared<Transform>("outer");
  outer->Translate({1, 0, 0});
  auto inner = std::make_shared<Transform>("inner");
  inner->Scale({2, 2, 2});
  auto geo = std::make_shared<Geometry>("geo");
  inner->AddChild(geo);
  outer->AddChild(inner);
  scene.AddGraph(outer);

  std::vector<std::string> order;
  glm::mat4 geoWorld(0.0f);
  Traverse(scene, [&](Node& n, const glm::mat4& world) {
    order.push_back(n.Name());
    if (&n == geo.get()) geoWorld = world;
  });
  EXPECT_EQ(order, (std::vector<std::string>{"scene", "outer", "inner", "geo"}));
  // The point (1,1,1) is scaled first, then translated: (3, 2, 2).
  const glm::vec4 p = geoWorld * glm::vec4(1, 1, 1, 1);
  EXPECT_FLOAT_EQ(p.x, 3.0f);
  EXPECT_FLOAT_EQ(p.y, 2.0f);
  EXPECT_FLOAT_EQ(p.z, 2.0f);
}

TEST(SceneGraph, transformRotateMatchesGlm) {
  Transform t;
  t.Rotate(glm::radians(90.0f), {0, 0, 1});
  const glm::vec4 p = t.Matrix() * glm::vec4(1, 0, 0, 1);
  EXPECT_NEAR(p.x, 0.0f, 1e-6);
  EXPECT_NEAR(p.y, 1.0f, 1e-6);
}

TEST(SceneGraph, geometryHoldsShapeAndAppearance) {
  Geometry geo("volume");
  geo.AddShape(std::make_shared<VolumeCube>(Box(-1, -1, -1, 1, 1, 1)));
  geo.SetAppearance(std::make_shared<Appearance>());
  ASSERT_EQ(geo.Shapes().size(), 1u);
  EXPECT_EQ(geo.Shapes()[0]->GetKind(), Shape::Kind::VolumeCube);
  auto& cube = static_cast<VolumeCube&>(*geo.Shapes()[0]);
  // Sampling is the renderer's until set: 0 means "derive it".
  EXPECT_EQ(cube.SampleDistance(), 0.0f);
  EXPECT_EQ(cube.VoxelSpacing(), 0.0f);
  EXPECT_EQ(cube.TextureBox(), Box(0, 0, 0, 1, 1, 1));
  EXPECT_THROW(geo.AddShape(nullptr), UsageError);
}

TEST(SceneGraph, meshBoxHasOutwardNormals) {
  const Mesh m = Mesh::MakeBox(Box(-1, -1, -1, 1, 1, 1));
  ASSERT_EQ(m.Indices().size(), 36u);
  for (std::size_t i = 0; i < m.Indices().size(); i += 3) {
    const glm::vec3 a = m.Positions()[m.Indices()[i]], b = m.Positions()[m.Indices()[i + 1]],
                    c = m.Positions()[m.Indices()[i + 2]];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    EXPECT_NEAR(glm::dot(n, m.Normals()[m.Indices()[i]]), 1.0f, 1e-6);
    EXPECT_GT(glm::dot(n, (a + b + c) / 3.0f), 0.0f);  // faces away from the centre
  }
}

TEST(SceneGraph, cameraMatricesMatchGlm) {
  Camera cam;
  cam.LookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
  cam.SetPerspective(0.8f, 0.5f, 50.0f);
  EXPECT_EQ(cam.ViewMatrix(), glm::lookAt(glm::vec3(0, 0, 5), glm::vec3(0), glm::vec3(0, 1, 0)));
  EXPECT_EQ(cam.ProjectionMatrix(2.0f), glm::perspective(0.8f, 2.0f, 0.5f, 50.0f));
  cam.SetOrthographic(4.0f, 0.5f, 50.0f);
  EXPECT_EQ(cam.ProjectionMatrix(2.0f), glm::ortho(-4.0f, 4.0f, -2.0f, 2.0f, 0.5f, 50.0f));
  EXPECT_THROW(cam.LookAt({1, 1, 1}, {1, 1, 1}, {0, 1, 0}), UsageError);
  EXPECT_THROW(cam.SetPerspective(0.8f, 0.0f, 1.0f), UsageError);
}

}  // namespace
}  // namespace aura
