// A scene with every node kind, shape kind and field of the public scene
// API set to a value other than its default, and one change per setter of
// that API (SceneChanges()), for the replication tests and the tests of the
// field-by-field comparator (support/SceneEquality.h).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Transform.h"

namespace aura::test {

struct EveryFieldScene {
  Scene scene{"stage"};
  std::shared_ptr<Transform> head = std::make_shared<Transform>("head");
  std::shared_ptr<Graph> group = std::make_shared<Graph>("group");
  std::shared_ptr<Geometry> volume = std::make_shared<Geometry>("volume");
  std::shared_ptr<Geometry> mesh = std::make_shared<Geometry>("mesh");
  std::shared_ptr<Light> light = std::make_shared<Light>("light");
  std::shared_ptr<Texture> voxels = std::make_shared<Texture>(Texture::Format::R16, 5, 4, 3);
  std::shared_ptr<Texture> lookup = std::make_shared<Texture>(Texture::Format::RGBA8, 4, 2);  // 2D, shared by both
  std::shared_ptr<TransferFunction> tf = std::make_shared<TransferFunction>(
      std::vector<TransferFunction::Point>{{0.1f, {0.1f, 0.2f, 0.3f, 0.0f}}, {0.6f, {0.9f, 0.8f, 0.7f, 0.5f}}},
      /*normalized*/ true);

  EveryFieldScene() {
    Camera& cam = *scene.GetCamera();
    cam.SetName("eye-cam");
    cam.LookAt({1, 2, 5}, {0.5f, 0.25f, 0}, {0, 0, 1});
    cam.SetPerspective(0.9f, 0.25f, 50.0f);
    cam.SetHeight(3.5f);  // kept for a later switch to orthographic
    glm::mat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = 0.1f * float(4 * c + r + 1);
    head->SetMatrix(m);
    for (unsigned z = 0; z < 3; ++z)
      for (unsigned y = 0; y < 4; ++y)
        for (unsigned x = 0; x < 5; ++x) voxels->Pixel(Color(float(x + 5 * y + 20 * z) / 64.0f), x, y, z);
    for (unsigned y = 0; y < 2; ++y)
      for (unsigned x = 0; x < 4; ++x) lookup->Pixel(Color(0.2f * x, 0.5f * y, 0.1f, 0.9f), x, y);
    for (Texture* t : {voxels.get(), lookup.get()}) {
      t->SetSpacing({0.5f, 0.75f, 2.0f});
      t->SetDirection(glm::mat3(0, 1, 0, -1, 0, 0, 0, 0, 1));
      t->SetOrigin({10.0f, -20.0f, 30.5f});
      t->SetValueRange({-1024.0f, 3071.0f});
    }
    auto cube = std::make_shared<VolumeCube>(Box(-1, -0.5f, -0.25f, 1, 0.5f, 0.25f));
    cube->SetTextureBox(Box(0.1f, 0.2f, 0.3f, 0.9f, 0.8f, 0.7f));
    cube->SetSampleDistance(0.01f);
    cube->SetVoxelSpacing(0.125f);
    volume->AddShape(cube);
    tf->SetOpacityUnit(0.75f);
    volume->SetAppearance(appearance({{0.1f, 0.2f, 0.3f, 0.4f}, {0.5f, 0.6f, 0.7f, 0.8f}, 4.0f}));
    volume->GetAppearance()->AddTexture(voxels);
    volume->GetAppearance()->AddTexture(lookup);
    volume->GetAppearance()->SetTransferFunction(tf);
    mesh->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(-0.2f, -0.3f, -0.4f, 0.2f, 0.3f, 0.4f))));
    mesh->SetAppearance(appearance({{1, 0, 0, 1}, {0.5f, 0.5f, 1, 1}, 8.0f}));
    mesh->GetAppearance()->AddTexture(lookup);
    light->SetPosition({1, 2, 3, 1});
    light->SetColor({0.9f, 0.8f, 0.7f, 0.6f});
    light->SetAmbient(0.35f);
    head->AddChild(volume);
    group->AddChild(mesh);
    group->AddChild(light);
    scene.AddGraph(head);
    scene.AddGraph(group);
  }

  // Gives every node and texture the id of its twin in other, which was
  // built the same way: then the two compare equal, as master and replica.
  void TakeIdsOf(const EveryFieldScene& other) {
    scene.AssignId(other.scene.Id());
    scene.GetCamera()->AssignId(other.scene.GetCamera()->Id());
    head->AssignId(other.head->Id());
    group->AssignId(other.group->Id());
    volume->AssignId(other.volume->Id());
    mesh->AssignId(other.mesh->Id());
    light->AssignId(other.light->Id());
    voxels->AssignId(other.voxels->Id());
    lookup->AssignId(other.lookup->Id());
  }

  static std::shared_ptr<Appearance> appearance(const Material& m) {
    auto a = std::make_shared<Appearance>();
    a->SetBlending(Appearance::Blending::None);
    a->SetMaterial(m);
    return a;
  }
  VolumeCube& cube() { return static_cast<VolumeCube&>(*volume->Shapes().at(0)); }
};

// One change of the scene through one setter of the public API: field is
// what SceneDifferences names for it. In this order each still reaches a
// node in the scene (removals and replacements come last).
struct SceneChange {
  const char* setter;
  const char* field;
  std::function<void(EveryFieldScene&)> apply;
};

// Every setter of include/aura/ that changes a scene, each at least once.
// Not here: Node::AssignId and Texture::AssignId (replicas keep the
// master's ids; the comparator's id checks cover them) and Texture::Crop
// (makes a new texture; AddTexture/SetTexture install one).
inline std::vector<SceneChange> SceneChanges() {
  using F = EveryFieldScene;
  return {
      {"Node::SetName", "name", [](F& f) { f.group->SetName("crowd"); }},
      {"Transform::Translate", "matrix[3]", [](F& f) { f.head->Translate({0, 0.5f, 0}); }},
      {"Transform::Rotate", "matrix[0]", [](F& f) { f.head->Rotate(0.3f, {0, 1, 0}); }},
      {"Transform::Scale", "matrix[2]", [](F& f) { f.head->Scale({1, 1, 3}); }},
      {"Transform::SetMatrix", "matrix[1][2]", [](F& f) {
         glm::mat4 m = f.head->Matrix();
         m[1][2] = -7.0f;
         f.head->SetMatrix(m);
       }},
      {"VolumeCube::SetBox", "box.min[0]", [](F& f) { f.cube().SetBox(Box(-2, -0.5f, -0.25f, 1, 0.5f, 0.25f)); }},
      {"VolumeCube::SetTextureBox", "textureBox.max[2]", [](F& f) { f.cube().SetTextureBox(Box(0.1f, 0.2f, 0.3f, 0.9f, 0.8f, 0.75f)); }},
      {"VolumeCube::SetSampleDistance", "sampleDistance", [](F& f) { f.cube().SetSampleDistance(0.02f); }},
      {"VolumeCube::SetVoxelSpacing", "voxelSpacing", [](F& f) { f.cube().SetVoxelSpacing(0.25f); }},
      {"Texture::Pixel", "data[", [](F& f) { f.voxels->Pixel(Color(0.25f), 4, 3, 2); }},
      {"Texture::MutableData", "data[5]", [](F& f) { f.lookup->MutableData()[5] = std::byte{0x42}; }},
      {"Texture::SetSpacing", "spacing[1]", [](F& f) { f.voxels->SetSpacing({0.5f, 1.5f, 2.0f}); }},
      {"Texture::SetDirection", "direction[2][2]", [](F& f) { f.voxels->SetDirection(glm::mat3(0, 1, 0, -1, 0, 0, 0, 0, -1)); }},
      {"Texture::SetOrigin", "origin[0]", [](F& f) { f.lookup->SetOrigin({11.0f, -20.0f, 30.5f}); }},
      {"Texture::SetValueRange", "valueRange[1]", [](F& f) { f.voxels->SetValueRange({-1024.0f, 1000.0f}); }},
      {"TransferFunction::AddPoint", "points.size", [](F& f) { f.tf->AddPoint(0.3f, {0.4f, 0.4f, 0.4f, 0.2f}); }},
      {"TransferFunction::SetPoints", "points[0].value", [](F& f) {
         f.tf->SetPoints({{0.05f, {0.1f, 0.2f, 0.3f, 0.0f}}, {0.6f, {0.9f, 0.8f, 0.7f, 0.5f}}});
       }},
      {"TransferFunction::SetNormalized", "normalized", [](F& f) { f.tf->SetNormalized(false); }},
      {"TransferFunction::SetOpacityUnit", "opacityUnit", [](F& f) { f.tf->SetOpacityUnit(1.5f); }},
      {"Appearance::SetBlending", "blending", [](F& f) { f.mesh->GetAppearance()->SetBlending(Appearance::Blending::Over); }},
      {"Appearance::SetMaterial", "material.shininess", [](F& f) {
         f.mesh->GetAppearance()->SetMaterial({{1, 0, 0, 1}, {0.5f, 0.5f, 1, 1}, 16.0f});
       }},
      {"Appearance::AddTexture", "textures.size", [](F& f) {
         f.mesh->GetAppearance()->AddTexture(std::make_shared<Texture>(Texture::Format::R32F, 3));
       }},
      {"Appearance::SetTexture", "texture 1", [](F& f) {
         f.volume->GetAppearance()->SetTexture(1, std::make_shared<Texture>(Texture::Format::RGBA32F, 2, 2, 2));
       }},
      {"Appearance::SetTransferFunction", "transferFunction/points[1].value", [](F& f) {
         f.volume->GetAppearance()->SetTransferFunction(std::make_shared<TransferFunction>(
             std::vector<TransferFunction::Point>{{0.1f, {0.1f, 0.2f, 0.3f, 0.0f}}, {0.7f, Color(1.0f)}}));
       }},
      {"Camera::LookAt", "eye[0]", [](F& f) { f.scene.GetCamera()->LookAt({3, 2, 5}, {0.5f, 0.25f, 0}, {0, 0, 1}); }},
      {"Camera::SetPerspective", "near", [](F& f) { f.scene.GetCamera()->SetPerspective(0.9f, 0.5f, 50.0f); }},
      {"Camera::SetFovY", "fovY", [](F& f) { f.scene.GetCamera()->SetFovY(1.1f); }},
      {"Camera::SetOrthographic", "projection", [](F& f) { f.scene.GetCamera()->SetOrthographic(3.5f, 0.5f, 50.0f); }},
      {"Camera::SetHeight", "height", [](F& f) { f.scene.GetCamera()->SetHeight(5.0f); }},
      {"Light::SetPosition", "position[3]", [](F& f) { f.light->SetPosition({1, 2, 3, 0}); }},
      {"Light::SetColor", "color[2]", [](F& f) { f.light->SetColor({0.9f, 0.8f, 0.1f, 0.6f}); }},
      {"Light::SetAmbient", "ambient", [](F& f) { f.light->SetAmbient(0.05f); }},
      {"Geometry::AddShape", "shapes.size", [](F& f) {
         f.volume->AddShape(std::make_shared<VolumeCube>(Box(1, -0.5f, -0.25f, 2, 0.5f, 0.25f)));
       }},
      {"Geometry::ClearShapes, Mesh::Mesh", "shape 0 (Mesh)/positions.size", [](F& f) {
         f.mesh->ClearShapes();
         f.mesh->AddShape(std::make_shared<Mesh>(std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                                 std::vector<glm::vec3>(3, {0, 0, 1}), std::vector<std::uint32_t>{0, 1, 2}));
       }},
      {"Appearance::SetTransferFunction(null)", "appearance/transferFunction: present vs none", [](F& f) {
         f.volume->GetAppearance()->SetTransferFunction(nullptr);
       }},
      {"Geometry::SetAppearance", "appearance: present vs none", [](F& f) { f.mesh->SetAppearance(nullptr); }},
      {"Scene::SetCamera", "camera", [](F& f) {
         auto cam = std::make_shared<Camera>("second-cam");
         cam->LookAt({0, 0, -4}, {0, 0, 0}, {0, 1, 0});
         f.scene.SetCamera(cam);
       }},
      {"Graph::AddChild (reparent)", "children", [](F& f) { f.head->AddChild(f.light); }},
      {"Scene::AddGraph", "children", [](F& f) { f.scene.AddGraph(std::make_shared<Graph>("extra")); }},
      {"Graph::RemoveChild", "children", [](F& f) { f.group->RemoveChild(*f.mesh); }},
  };
}

}  // namespace aura::test
