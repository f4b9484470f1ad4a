// Reactors (Aura's reactor concept): objects on the master that turn input
// events into changes of the scene graph. The change is ordinary scene state
// (the camera, a transfer function), so the frame's replicated delta carries
// it to every slave; no reactor runs on a slave. docs/interactive.md.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "aura/Event.h"
#include "aura/TransferFunction.h"

namespace aura {

class Scene;

class Reactor {
 public:
  virtual ~Reactor() = default;
  // Returns whether the event changed the scene.
  virtual bool React(const InputEvent& event, Scene& scene) = 0;
};

// Orbit, zoom and pan of the scene's camera, turntable style about the
// camera's up vector:
// - left drag orbits the eye about the centre: radiansPerPixel of azimuth
//   per pixel right (the eye moves left), of elevation per pixel down (the
//   eye rises); the elevation stays within maxElevation of the horizon;
// - right drag, or shift + left drag, pans eye and centre in the view plane
//   so the point under the cursor follows it (the frustum's height at the
//   centre over the viewport's height, per pixel);
// - the wheel zooms: each step up scales the eye's distance by zoomPerStep,
//   clamped to [minDistance, maxDistance].
class TrackballReactor : public Reactor {
 public:
  struct Options {
    float radiansPerPixel = 0.01f;
    float maxElevation = 1.5533430f;  // 89 degrees
    float zoomPerStep = 0.9f;
    float minDistance = 0.1f;
    float maxDistance = 100.0f;
    float viewportHeight = 512.0f;  // pixels; Resize events update it
  };

  TrackballReactor() : TrackballReactor(Options{}) {}
  explicit TrackballReactor(Options options);
  bool React(const InputEvent& event, Scene& scene) override;
  bool Dragging() const { return mode_ != Mode::None; }

 private:
  enum class Mode : std::uint8_t { None, Orbit, Pan };
  Options options_;
  Mode mode_ = Mode::None;
  double lastX_ = 0, lastY_ = 0;
};

// Keys (GLFW codes) that change a transfer function and take screenshots:
// - Left / Right: the window's level (centre) down / up by levelStep of the
//   function's value span;
// - Up / Down: the window's width times / over widthFactor;
// - P: the next of `presets` (the window is reset); R: back to the function
//   it started with, window reset;
// - S: calls `screenshot`.
// The window maps the function it started from (or the current preset): a
// control point at value v moves to c + offset + (v - c) * scale, where c is
// the centre of that function's value span. The function is changed in
// place, so every Appearance that holds it sees the change.
class KeyReactor : public Reactor {
 public:
  struct Options {
    float levelStep = 0.05f;
    float widthFactor = 1.25f;
    std::vector<TransferFunction> presets;  // cycled by P
    std::function<void()> screenshot;       // called on S; none: S does nothing
  };

  static constexpr int kLeft = 263, kRight = 262, kUp = 265, kDown = 264;
  static constexpr int kP = 80, kR = 82, kS = 83;

  KeyReactor(std::shared_ptr<TransferFunction> tf, Options options);
  bool React(const InputEvent& event, Scene& scene) override;

 private:
  void apply();
  std::shared_ptr<TransferFunction> tf_;
  Options options_;
  TransferFunction original_;
  TransferFunction base_;  // what the window maps: original_ or a preset
  std::size_t preset_ = 0;  // the next preset P picks
  float offset_ = 0.0f, scale_ = 1.0f;
};

}  // namespace aura
