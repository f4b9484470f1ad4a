// A volume and meshes, animated in Step(): a procedural volume (a soft
// shell, made voxel by voxel) with a ring of opaque boxes that orbits it,
// and the volume itself turning the other way. Every frame the renderer
// sees the changed transforms; on a cluster the master sends only them.
#include <cmath>
#include <memory>

#include "aura/Application.h"
#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Transform.h"

namespace {

// A 64^3 shell: density 1 at radius 0.7 of the box, falling off to 0.
std::shared_ptr<aura::Texture> makeShell() {
  const unsigned n = 64;
  auto texture = std::make_shared<aura::Texture>(aura::Texture::Format::R8, n, n, n);
  for (unsigned z = 0; z < n; ++z)
    for (unsigned y = 0; y < n; ++y)
      for (unsigned x = 0; x < n; ++x) {
        const glm::vec3 p = (glm::vec3(x, y, z) + 0.5f) / float(n) * 2.0f - 1.0f;
        const float density = std::max(0.0f, 1.0f - std::abs(glm::length(p) - 0.7f) * 8.0f);
        texture->Pixel(aura::Color(density), x, y, z);
      }
  return texture;
}

class AnimatedScene : public aura::Application {
  void Build(aura::Scene& scene) override {
    scene.GetCamera()->SetPerspective(0.8f, 0.1f, 20.0f);
    scene.GetCamera()->LookAt(glm::vec3(0, -3.5f, 1.5f), glm::vec3(0), glm::vec3(0, 0, 1));

    volumeSpin_ = std::make_shared<aura::Transform>("volume spin");
    auto volume = std::make_shared<aura::Geometry>("shell");
    volume->AddShape(std::make_shared<aura::VolumeCube>(aura::Box(-0.8f, -0.8f, -0.8f, 0.8f, 0.8f, 0.8f)));
    volume->SetAppearance(std::make_shared<aura::Appearance>());
    volume->GetAppearance()->AddTexture(makeShell());
    volume->GetAppearance()->SetTransferFunction(
        std::make_shared<aura::TransferFunction>(aura::TransferFunctionPreset("grayscale")));
    volumeSpin_->AddChild(volume);
    scene.AddGraph(volumeSpin_);

    ringSpin_ = std::make_shared<aura::Transform>("ring spin");
    for (int i = 0; i < 6; ++i) {
      const float angle = float(i) * 2.0f * 3.14159265f / 6.0f;
      const glm::vec3 centre(1.3f * std::cos(angle), 1.3f * std::sin(angle), 0.0f);
      auto box = std::make_shared<aura::Geometry>("box " + std::to_string(i));
      box->AddShape(std::make_shared<aura::Mesh>(aura::Mesh::MakeBox(aura::Box(centre - 0.15f, centre + 0.15f))));
      box->SetAppearance(std::make_shared<aura::Appearance>());
      box->GetAppearance()->SetBlending(aura::Appearance::Blending::None);  // opaque, depth-tested
      aura::Material material;
      material.diffuse = aura::Color(0.9f, 0.3f + 0.1f * float(i), 0.2f, 1.0f);
      box->GetAppearance()->SetMaterial(material);
      ringSpin_->AddChild(box);
    }
    scene.AddGraph(ringSpin_);
  }

  // dt is the wall-clock time of the last frame; headless runs animate by
  // frame instead, so that every run writes the same frames.
  void Step(double dt) override {
    const float t = FrameCount() > 0 ? float(frame_++) / float(FrameCount()) : float(time_ += dt) * 0.1f;
    ringSpin_->SetMatrix(glm::mat4(1.0f));
    ringSpin_->Rotate(t * 2.0f * 3.14159265f, glm::vec3(0, 0, 1));
    volumeSpin_->SetMatrix(glm::mat4(1.0f));
    volumeSpin_->Rotate(-t * 3.14159265f, glm::vec3(0, 0, 1));
  }

  std::shared_ptr<aura::Transform> volumeSpin_, ringSpin_;
  unsigned frame_ = 0;
  double time_ = 0;
};

}  // namespace

int main(int argc, char** argv) { return aura::Run<AnimatedScene>(argc, argv); }
