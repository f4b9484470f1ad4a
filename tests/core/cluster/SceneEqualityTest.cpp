// The field-by-field comparator of the replication tests
// (support/SceneEquality.h) cannot pass silently: a change through any
// setter of the public scene API, on one side only, is reported by the
// field it changed, with the node, the path and both values.
#include <gtest/gtest.h>

#include <algorithm>

#include "support/EveryFieldScene.h"
#include "support/SceneEquality.h"

namespace aura {
namespace {

using test::EveryFieldScene;
using test::SceneDifferences;

bool mentions(const std::vector<std::string>& diffs, const std::string& text) {
  return std::any_of(diffs.begin(), diffs.end(), [&](const std::string& d) { return d.find(text) != std::string::npos; });
}

std::string listed(const std::vector<std::string>& diffs) {
  std::string s;
  for (const auto& d : diffs) s += "\n  " + d;
  return s;
}

TEST(SceneEquality, twinsBuiltAlikeWithTheSameIdsAreEqual) {
  EveryFieldScene a, b;
  EXPECT_FALSE(SceneDifferences(a.scene, b.scene).empty());  // the ids differ
  b.TakeIdsOf(a);
  EXPECT_EQ(SceneDifferences(a.scene, b.scene), std::vector<std::string>{});
  EXPECT_TRUE(test::ScenesEqual(a.scene, b.scene));
}

TEST(SceneEquality, aChangeThroughEverySetterIsReportedByItsField) {
  for (const auto& change : test::SceneChanges()) {
    SCOPED_TRACE(change.setter);
    EveryFieldScene a, b;
    b.TakeIdsOf(a);
    change.apply(b);
    const auto diffs = SceneDifferences(a.scene, b.scene);
    EXPECT_TRUE(mentions(diffs, change.field)) << "expected " << change.field << " among:" << listed(diffs);
  }
}

TEST(SceneEquality, aDifferenceNamesTheNodeTheFieldAndBothValues) {
  EveryFieldScene a, b;
  b.TakeIdsOf(a);
  glm::mat4 m = a.head->Matrix();
  m[3][1] = 0.5f;
  a.head->SetMatrix(m);
  m[3][1] = 0.0f;
  b.head->SetMatrix(m);
  b.voxels->Pixel(Color(1.0f), 1, 0, 0);  // texel 1, 1024 of R16 (bytes 2 and 3: 00 04), to 65535
  const std::string head = "node " + std::to_string(a.head->Id()) + " (Transform 'head')";
  const std::string texture = "node " + std::to_string(a.volume->Id()) + " (Geometry 'volume')/appearance/texture 0 (id " +
                              std::to_string(a.voxels->Id()) + ")";
  EXPECT_EQ(SceneDifferences(a.scene, b.scene),
            (std::vector<std::string>{head + "/matrix[3][1]: 0.5 vs 0", texture + "/data[2]: 0x00 vs 0xff (and 1 more)"}));
  const auto result = test::ScenesEqual(a.scene, b.scene);
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("2 difference(s)"), std::string::npos) << result.message();
}

// What only a constructor sets: texture format and size, node type, shape kind.
TEST(SceneEquality, whatOnlyAConstructorSetsIsComparedToo) {
  EveryFieldScene a, b;
  b.TakeIdsOf(a);
  auto texture = std::make_shared<Texture>(Texture::Format::R8, 5, 4, 4);
  texture->AssignId(a.voxels->Id());
  b.volume->GetAppearance()->SetTexture(0, texture);
  b.mesh->ClearShapes();
  b.mesh->AddShape(std::make_shared<VolumeCube>(Box()));
  auto camera = std::make_shared<Camera>("light");  // where b's light was
  camera->AssignId(a.light->Id());
  b.group->RemoveChild(*b.light);
  b.group->AddChild(camera);
  const auto diffs = SceneDifferences(a.scene, b.scene);
  for (const char* field : {"texture 0 (id", "/format: R16 vs R8", "/sizeZ: 3 vs 4", "/data.size: 120 vs 80",
                            "(Light 'light')/type: Light vs Camera",
                            "(Geometry 'mesh')/shape 0 (Mesh)/kind: Mesh vs VolumeCube"})
    EXPECT_TRUE(mentions(diffs, field)) << field << " among:" << listed(diffs);
}

TEST(SceneEquality, missingAndExtraChildrenAreNamedByTheirIds) {
  EveryFieldScene a, b;
  b.TakeIdsOf(a);
  b.group->RemoveChild(*b.light);
  const auto diffs = SceneDifferences(a.scene, b.scene);
  const std::string want = "node " + std::to_string(a.group->Id()) + " (Graph 'group')/children: [" +
                           std::to_string(a.mesh->Id()) + ", " + std::to_string(a.light->Id()) + "] vs [" +
                           std::to_string(a.mesh->Id()) + "]";
  EXPECT_EQ(diffs, std::vector<std::string>{want});
}

}  // namespace
}  // namespace aura
