// What a processor chain works on for one frame.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "aura/Event.h"
#include "aura/Image.h"

namespace aura {

class Environment;
class RenderTarget;
class Scene;

struct Frame {
  Frame(Scene& s, Environment& e, RenderTarget& t) : scene(s), environment(e), target(t) {}

  Scene& scene;
  Environment& environment;
  RenderTarget& target;         // the renderer draws here
  std::uint64_t number = 0;     // 0 for the first frame
  double dt = 0.0;              // seconds since the previous frame
  std::vector<InputEvent> events;  // input of this frame
  std::optional<Image> image;   // the read-back colour buffer, once a processor has read it
  // Application::RequestScreenshot() asked for this frame's picture. The
  // transmit processor hands it to the display server (which has the
  // composited frame) and clears it; otherwise the app writes frame.image.
  bool screenshot = false;
  // Set by a processor when the session is over (the master said goodbye):
  // no later processor runs and the process shuts down.
  bool endSession = false;
};

}  // namespace aura
