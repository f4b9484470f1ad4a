// aura-volume: the master application. Loads a volume and a transfer
// function and/or builds opaque boxes (--boxes, a mesh scene for stencil
// mode), and renders a camera orbit, locally (Server mode="local") or
// through the cluster (mode="remote"). Input steers it through the library's
// reactors (docs/interactive.md): the orbit stops at the first input.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "aura/Application.h"
#include "aura/Camera.h"
#include "aura/Config.h"
#include "aura/Environment.h"
#include "aura/Geometry.h"
#include "aura/Reactor.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Volume.h"

namespace {

constexpr float kPi = 3.14159265f;

class VolumeApp : public aura::Application {
 public:
  void Options(CLI::App& cli) override {
    cli.description("Renders a volume (CT, MRI) by ray casting or slicing (Renderer.method): a camera orbit to PNG frames, or a window.");
    cli.add_option("--volume", volumePath_,
                   "volume file: .mhd/.mha, .nrrd/.nhdr, .nii/.nii.gz, or .raw with --raw-* (needed unless --boxes)");
    cli.add_option("--boxes", boxes_, "N opaque boxes in a grid, each its own colour, overlapping in depth (meshes)")
        ->check(CLI::Range(1u, 4096u));
    cli.callback([this] {
      if (volumePath_.empty() && boxes_ == 0) throw CLI::RequiredError("--volume");
    });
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
    cli.add_option("--eye", eyes_,
                   "X Y Z: a camera position (volume radius 1) looking at the centre; repeatable: frame i uses the "
                   "(i mod count)-th, instead of the orbit")
        ->expected(3)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cli.add_flag("--print-camera", printCamera_,
                 "print \"camera: frame N eye X Y Z\" whenever input has moved the camera (for scripts and tests)");
  }

  void Build(aura::Scene& scene) override {
    addBoxes(scene);
    scene.GetCamera()->SetPerspective(0.6f, 0.1f, 20.0f);
    placeCamera();
    aura::TrackballReactor::Options trackball;
    trackball.minDistance = 1.2f;
    trackball.maxDistance = 20.0f;
    trackball.viewportHeight = float(GetEnvironment().GetConfig().display.height);
    AddReactor(std::make_shared<aura::TrackballReactor>(trackball));
    if (volumePath_.empty()) return;
    if (!rawSize_.empty()) {
      options_.raw = true;
      options_.rawSize = {rawSize_[0], rawSize_[1], rawSize_[2]};
    }
    if (window_.size() == 2) options_.window = glm::vec2(window_[0], window_[1]);
    auto texture = aura::LoadTexture(volumePath_, options_);

    // The box keeps the physical aspect ratio; its largest side is 2.
    auto volume = std::make_shared<aura::Geometry>("volume");
    volume->AddShape(std::make_shared<aura::VolumeCube>(aura::VolumeBox(*texture, 2.0f)));
    volume->SetAppearance(std::make_shared<aura::Appearance>());
    volume->GetAppearance()->AddTexture(texture);
    auto tf = std::make_shared<aura::TransferFunction>(aura::TransferFunctionFromSpec(tf_));
    volume->GetAppearance()->SetTransferFunction(tf);
    scene.AddGraph(volume);
    aura::KeyReactor::Options keys;
    for (const std::string& name : aura::TransferFunctionPresetNames())
      keys.presets.push_back(aura::TransferFunctionPreset(name));
    keys.screenshot = [this] { RequestScreenshot(); };
    AddReactor(std::make_shared<aura::KeyReactor>(tf, std::move(keys)));
  }

  void Step(double /*dt*/) override {
    // Headless: a full orbit over the frames, until input steers the camera.
    const unsigned frames = FrameCount();
    if (frames > 0) azimuth_ = 2.0f * kPi * float(frame_) / float(frames);
    ++frame_;
    if (!steered_) return placeCamera();
    const glm::vec3 eye = GetScene().GetCamera()->Eye();
    if (printCamera_ && eye != printedEye_) {
      std::printf("camera: frame %u eye %.6f %.6f %.6f\n", frame_ - 1, double(eye.x), double(eye.y), double(eye.z));
      std::fflush(stdout);
      printedEye_ = eye;
    }
  }

  void React(const aura::InputEvent& e) override {
    using Kind = aura::InputEvent::Kind;
    if (e.kind != Kind::Resize && e.kind != Kind::Close) steered_ = true;
  }

 private:
  // boxes_ boxes in the cells of a k x k x k grid over [-0.9, 0.9]^3 (x
  // fastest), 70% of a cell wide, so that from an oblique view they hide
  // each other without ever touching (no two surfaces share a depth). Hues
  // go round the colour wheel.
  void addBoxes(aura::Scene& scene) const {
    if (boxes_ == 0) return;
    const unsigned k = unsigned(std::ceil(std::cbrt(double(boxes_)) - 1e-9));
    const float cell = 1.8f / float(k);
    for (unsigned i = 0; i < boxes_; ++i) {
      const glm::vec3 index(float(i % k), float(i / k % k), float(i / (k * k)));
      const glm::vec3 centre = glm::vec3(-0.9f) + (index + 0.5f) * cell;
      const glm::vec3 half(0.35f * cell);
      auto box = std::make_shared<aura::Geometry>("box " + std::to_string(i));
      box->AddShape(std::make_shared<aura::Mesh>(aura::Mesh::MakeBox(aura::Box(centre - half, centre + half))));
      aura::Material material;
      material.diffuse = hue(float(i) / float(boxes_));
      box->SetAppearance(std::make_shared<aura::Appearance>());
      box->GetAppearance()->SetBlending(aura::Appearance::Blending::None);
      box->GetAppearance()->SetMaterial(material);
      scene.AddGraph(box);
    }
  }

  // A saturated colour of hue h in [0, 1) (HSV with s = 0.7, v = 0.9).
  static aura::Color hue(float h) {
    const float v = 0.9f, s = 0.7f, sector = h * 6.0f, f = sector - std::floor(sector);
    const float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    switch (int(sector) % 6) {
      case 0: return {v, t, p, 1.0f};
      case 1: return {q, v, p, 1.0f};
      case 2: return {p, v, t, 1.0f};
      case 3: return {p, q, v, 1.0f};
      case 4: return {t, p, v, 1.0f};
      default: return {v, p, q, 1.0f};
    }
  }

  // Orbit around the volume's z axis (the patient's long axis for CT and MRI).
  void placeCamera() {
    if (!eyes_.empty()) {
      const std::size_t i = 3 * ((frame_ == 0 ? 0 : frame_ - 1) % (eyes_.size() / 3));
      const glm::vec3 eye(eyes_[i], eyes_[i + 1], eyes_[i + 2]);
      // z up, unless the eye lies on the z axis.
      const bool onAxis = std::abs(eye.x) < 1e-6f && std::abs(eye.y) < 1e-6f;
      GetScene().GetCamera()->LookAt(eye, glm::vec3(0.0f), onAxis ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1));
      return;
    }
    const float el = elevation_ * kPi / 180.0f;
    const glm::vec3 eye = distance_ * glm::vec3(std::cos(el) * std::sin(azimuth_),
                                                -std::cos(el) * std::cos(azimuth_), std::sin(el));
    GetScene().GetCamera()->LookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f));
  }

  std::string volumePath_;
  std::string tf_ = "ct-bone";
  std::vector<float> window_;
  std::vector<unsigned> rawSize_;
  std::vector<float> eyes_;  // x y z triples
  unsigned boxes_ = 0;
  aura::VolumeOptions options_;
  float azimuth_ = 0.0f;
  float elevation_ = 15.0f;
  float distance_ = 3.6f;
  unsigned frame_ = 0;
  bool steered_ = false;  // input came: the reactors own the camera
  bool printCamera_ = false;
  glm::vec3 printedEye_{0.0f};
};

}  // namespace

int main(int argc, char** argv) { return aura::Run<VolumeApp>(argc, argv); }
