// Meshes dealt out to the ranks (stencil mode): each mesh is drawn by exactly
// one rank, the assignment survives re-application and scene updates, and
// the ranks' renders resolved by depth give the render of the whole scene.
#include "core/sortlast/MeshAssignment.h"

#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/Transform.h"
#include "aura/sdk/RenderTarget.h"
#include "displayserver/StencilCompositor.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

std::shared_ptr<Geometry> boxGeometry(const std::string& name, glm::vec3 centre, float half, Color colour) {
  auto g = std::make_shared<Geometry>(name);
  g->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(centre - half, centre + half))));
  auto appearance = std::make_shared<Appearance>();
  Material material;
  material.diffuse = colour;
  appearance->SetMaterial(material);
  g->SetAppearance(appearance);
  return g;
}

// Eleven mesh geometries, some under a group and a transform, one with two
// meshes, plus a volume and an empty geometry that are no mesh geometries.
void buildMixedScene(Scene& scene) {
  auto group = std::make_shared<Graph>();
  auto moved = std::make_shared<Transform>();
  for (int i = 0; i < 11; ++i) {
    auto g = boxGeometry("mesh " + std::to_string(i), glm::vec3(float(i), 0, 0), 0.4f, Color(1.0f));
    if (i == 4) g->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(glm::vec3(0), glm::vec3(1)))));
    (i < 3 ? scene : i < 7 ? static_cast<Graph&>(*group) : static_cast<Graph&>(*moved)).AddChild(g);
    if (i == 5) {
      auto volume = std::make_shared<Geometry>("volume");
      volume->AddShape(std::make_shared<VolumeCube>(Box(glm::vec3(-1), glm::vec3(1))));
      volume->SetAppearance(std::make_shared<Appearance>());
      volume->GetAppearance()->AddTexture(std::make_shared<Texture>(Texture::Format::R8, 4, 4, 4));
      group->AddChild(volume);
      group->AddChild(std::make_shared<Geometry>("empty"));
    }
  }
  scene.AddGraph(group);
  scene.AddGraph(moved);
}

// Per geometry name: how many of its shapes are meshes the renderer draws.
std::map<std::string, int> drawnMeshes(Scene& scene) {
  std::map<std::string, int> drawn;
  Traverse(scene, [&](Node& node, const glm::mat4&) {
    if (node.Type() != NodeType::Geometry) return;
    auto& g = static_cast<Geometry&>(node);
    for (const auto& s : g.Shapes())
      if (s->GetKind() == Shape::Kind::Mesh && !dynamic_cast<const HiddenMesh*>(s.get())) ++drawn[g.Name()];
  });
  return drawn;
}

TEST(MeshAssignment, everyMeshIsDrawnByExactlyOneRankForEveryWorldSize) {
  for (unsigned n = 1; n <= 8; ++n) {
    std::map<std::string, int> total;
    for (unsigned rank = 0; rank < n; ++rank) {
      Scene scene;
      buildMixedScene(scene);
      const std::vector<Geometry*> mine = AssignMeshesToRank(scene, rank, n);
      const auto drawn = drawnMeshes(scene);
      std::size_t drawing = 0;
      for (const auto& [name, count] : drawn) {
        total[name] += count;
        drawing += count > 0;
      }
      EXPECT_EQ(mine.size(), drawing) << "rank " << rank << " of " << n;
      for (const Geometry* g : mine) {
        const int i = std::stoi(g->Name().substr(5));
        EXPECT_EQ(MeshOwner(std::size_t(i), n), rank) << g->Name();
        EXPECT_EQ(i % int(n), int(rank)) << g->Name();
      }
    }
    ASSERT_EQ(total.size(), 11u) << "n=" << n;
    for (const auto& [name, count] : total) EXPECT_EQ(count, name == "mesh 4" ? 2 : 1) << name << " n=" << n;
  }
}

TEST(MeshAssignment, reapplyingChangesNothingAndHiddenMeshesComeBackWhenTheirIndexMoves) {
  Scene scene;
  buildMixedScene(scene);
  AssignMeshesToRank(scene, 1, 3);
  auto first = std::static_pointer_cast<Geometry>(scene.Children()[0]);  // "mesh 0": rank 0's
  const std::shared_ptr<Shape> hidden = first->Shapes()[0];
  ASSERT_NE(dynamic_cast<const HiddenMesh*>(hidden.get()), nullptr);
  const std::shared_ptr<Shape> original = static_cast<const HiddenMesh&>(*hidden).Hidden();
  AssignMeshesToRank(scene, 1, 3);
  EXPECT_EQ(first->Shapes()[0], hidden);  // not rebuilt

  // A new mesh geometry in front of the others shifts every index by one:
  // "mesh 0" becomes index 1, rank 1's, and gets its own mesh back.
  Scene shifted;
  shifted.AddGraph(boxGeometry("new", glm::vec3(0), 0.1f, Color(1.0f)));
  shifted.AddGraph(first);
  const auto mine = AssignMeshesToRank(shifted, 1, 3);
  ASSERT_EQ(mine.size(), 1u);
  EXPECT_EQ(mine[0], first.get());
  EXPECT_EQ(first->Shapes()[0], original);
}

TEST(MeshAssignment, meshesAnUpdateReplacedAreDealtOutAfresh) {
  Scene scene;
  buildMixedScene(scene);
  AssignMeshesToRank(scene, 1, 2);
  auto first = std::static_pointer_cast<Geometry>(scene.Children()[0]);
  // The replica rebuilds an updated geometry's shapes whole.
  first->ClearShapes();
  first->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(glm::vec3(0), glm::vec3(2)))));
  AssignMeshesToRank(scene, 1, 2);
  const auto* hidden = dynamic_cast<const HiddenMesh*>(first->Shapes()[0].get());
  ASSERT_NE(hidden, nullptr);
  EXPECT_EQ(static_cast<const Mesh&>(*hidden->Hidden()).Positions()[0], glm::vec3(2, 0, 0));
  EXPECT_THROW(AssignMeshesToRank(scene, 2, 2), UsageError);
}

// --- rendering -----------------------------------------------------------------

constexpr unsigned kWidth = 64, kHeight = 48;

// Eight boxes in a 2x2x2 grid with gaps, seen obliquely: they hide each
// other, and no two surfaces touch.
void buildBoxes(Scene& scene) {
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 centre(i % 2 ? 0.45f : -0.45f, i / 2 % 2 ? 0.45f : -0.45f, i / 4 ? 0.45f : -0.45f);
    scene.AddGraph(boxGeometry("box " + std::to_string(i), centre, 0.3f,
                               Color(0.2f + 0.1f * float(i), 1.0f - 0.1f * float(i), float(i % 3) / 2.0f, 1.0f)));
  }
  scene.GetCamera()->SetPerspective(0.8f, 0.1f, 20.0f);
  scene.GetCamera()->LookAt(glm::vec3(2.1f, -2.6f, 1.7f), glm::vec3(0.0f), glm::vec3(0, 0, 1));
}

TEST(MeshAssignment, ranksRenderingTheirMeshesResolveByDepthToTheWholeRender) {
  Environment env(test::RenderConfig("rgba8", kWidth, kHeight), "default");
  Scene whole;
  buildBoxes(whole);
  const Image expected = test::Render(env, whole);
  const CpuDepthCompositor resolve;
  for (unsigned n = 1; n <= 5; ++n) {
    std::vector<Tile> ranks;
    for (unsigned r = 0; r < n; ++r) {
      Scene scene;
      buildBoxes(scene);
      AssignMeshesToRank(scene, r, n);
      Image colour = test::Render(env, scene);
      ranks.push_back(Tile{FullRegion(colour), std::move(colour), Tile::kFinalLayer, env.Target().ReadDepth()});
    }
    const Image result = resolve.Resolve(kWidth, kHeight, Image::Format::RGBA8, ranks);
    EXPECT_EQ(std::memcmp(result.Data(), expected.Data(), expected.ByteSize()), 0) << "n=" << n;
    // With several ranks none draws the whole image.
    for (unsigned r = 0; n > 1 && r < n; ++r)
      EXPECT_NE(std::memcmp(ranks[r].pixels.Data(), expected.Data(), expected.ByteSize()), 0) << r << " of " << n;
  }
}

}  // namespace
}  // namespace aura
