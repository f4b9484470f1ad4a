// aura-volume: the master application. Loads a volume and a transfer
// function, builds the scene graph and renders a camera orbit, locally
// (Server mode="local") or through the cluster (mode="remote").
#include <CLI/CLI.hpp>

#include <cmath>
#include <memory>
#include <optional>

#include "aura/Application.h"
#include "aura/Camera.h"
#include "aura/Config.h"
#include "aura/Environment.h"
#include "aura/Geometry.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Volume.h"

namespace {

constexpr float kPi = 3.14159265f;

class VolumeApp : public aura::Application {
 public:
  void Options(CLI::App& cli) override {
    cli.description("Renders a volume (CT, MRI) by 3D-texture slicing: a camera orbit to PNG frames, or a window.");
    cli.add_option("--volume", volumePath_, "volume file: .mhd/.mha, .nrrd/.nhdr, .nii/.nii.gz, or .raw with --raw-*")
        ->required();
    cli.add_option("--tf", tf_, "transfer function: a preset (ct-bone, ct-skin, mri-brain, grayscale) or a file")
        ->capture_default_str();
    cli.add_option("--window", window_, "window center and width in data units, e.g. 300 1500")->expected(2);
    cli.add_option("--raw-size", rawSize_, "size x y z of a headerless raw volume")->expected(3);
    cli.add_option("--raw-type", options_.rawType, "voxel type of a raw volume: int8 uint8 int16 uint16 float32")
        ->capture_default_str();
    cli.add_option("--raw-header", options_.rawHeaderBytes, "bytes to skip at the start of a raw volume");
    cli.add_flag("--raw-big-endian", options_.rawBigEndian, "raw voxels are big-endian");
    cli.add_option("--elevation", elevation_, "camera elevation above the orbit plane, degrees")->capture_default_str();
    cli.add_option("--distance", distance_, "camera distance from the volume centre (volume radius 1)")
        ->capture_default_str();
  }

  void Build(aura::Scene& scene) override {
    if (!rawSize_.empty()) {
      options_.raw = true;
      options_.rawSize = {rawSize_[0], rawSize_[1], rawSize_[2]};
    }
    if (window_.size() == 2) options_.window = glm::vec2(window_[0], window_[1]);
    auto texture = aura::LoadTexture(volumePath_, options_);

    // The box keeps the physical aspect ratio; its largest side is 2.
    const glm::vec3 extent = glm::vec3(texture->Size()) * texture->Spacing();
    const glm::vec3 half = extent / std::max({extent.x, extent.y, extent.z});
    const unsigned slices = GetEnvironment().GetConfig().renderer.slices;

    auto volume = std::make_shared<aura::Geometry>("volume");
    volume->AddShape(std::make_shared<aura::VolumeCube>(slices, aura::Box(-half, half)));
    volume->SetAppearance(std::make_shared<aura::Appearance>());
    volume->GetAppearance()->AddTexture(texture);
    volume->GetAppearance()->SetTransferFunction(
        std::make_shared<aura::TransferFunction>(aura::TransferFunctionFromSpec(tf_)));
    scene.AddGraph(volume);
    scene.GetCamera()->SetPerspective(0.6f, 0.1f, 20.0f);
    placeCamera();
  }

  void Step(double dt) override {
    // Headless: a full orbit over the frames. Window: a slow turn unless the user drags.
    const unsigned frames = FrameCount();
    if (frames > 0)
      azimuth_ = 2.0f * kPi * float(frame_) / float(frames);
    else if (!dragging_)
      azimuth_ += float(dt) * 0.3f;
    ++frame_;
    placeCamera();
  }

  void React(const aura::InputEvent& e) override {
    using Kind = aura::InputEvent::Kind;
    if (e.kind == Kind::MouseButton) {
      dragging_ = e.action == 1;
      lastX_ = e.x;
      lastY_ = e.y;
    } else if (e.kind == Kind::MouseMove && dragging_) {
      azimuth_ -= float(e.x - lastX_) * 0.01f;
      elevation_ = std::clamp(elevation_ + float(e.y - lastY_) * 0.5f, -89.0f, 89.0f);
      lastX_ = e.x;
      lastY_ = e.y;
    } else if (e.kind == Kind::Scroll) {
      distance_ = std::clamp(distance_ * std::pow(0.9f, float(e.y)), 1.2f, 20.0f);
    } else if (e.kind == Kind::Key && e.action != 0) {
      // GLFW key codes: arrows 262..265, '=' 61, '-' 45.
      if (e.key == 263) azimuth_ += 0.1f;
      if (e.key == 262) azimuth_ -= 0.1f;
      if (e.key == 265) elevation_ = std::min(elevation_ + 5.0f, 89.0f);
      if (e.key == 264) elevation_ = std::max(elevation_ - 5.0f, -89.0f);
      if (e.key == 61) distance_ = std::max(distance_ * 0.9f, 1.2f);
      if (e.key == 45) distance_ = std::min(distance_ / 0.9f, 20.0f);
    }
  }

 private:
  // Orbit around the volume's z axis (the patient's long axis for CT and MRI).
  void placeCamera() {
    const float el = elevation_ * kPi / 180.0f;
    const glm::vec3 eye = distance_ * glm::vec3(std::cos(el) * std::sin(azimuth_),
                                                -std::cos(el) * std::cos(azimuth_), std::sin(el));
    GetScene().GetCamera()->LookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f));
  }

  std::string volumePath_;
  std::string tf_ = "ct-bone";
  std::vector<float> window_;
  std::vector<unsigned> rawSize_;
  aura::VolumeOptions options_;
  float azimuth_ = 0.0f;
  float elevation_ = 15.0f;
  float distance_ = 3.6f;
  unsigned frame_ = 0;
  bool dragging_ = false;
  double lastX_ = 0, lastY_ = 0;
};

}  // namespace

int main(int argc, char** argv) { return aura::Run<VolumeApp>(argc, argv); }
