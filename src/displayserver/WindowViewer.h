// The display's window (Display mode="window", docs/interactive.md): each
// assembled frame goes into a GLFW window of its own, and the window's
// pointer and key events go back to the master as the display's input.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aura/Config.h"
#include "aura/Event.h"
#include "aura/Image.h"

namespace aura {

class RenderContext;

// A window of Display width x height titled "TITLE: frame N, F fps"; one
// that was covered or remapped shows the last frame again. GLFW wants one
// thread: construct, Show and Poll on the thread that runs the display
// server. Each makes `restore` (the display's compositing context, if any)
// current again after its GL work.
class WindowViewer {
 public:
  // RenderError when no window can open (no DISPLAY?).
  explicit WindowViewer(const Config& config, RenderContext* restore = nullptr);
  ~WindowViewer();
  WindowViewer(const WindowViewer&) = delete;
  WindowViewer& operator=(const WindowViewer&) = delete;

  // One texture upload and one blit, scaled to the window; no vsync wait.
  void Show(std::uint64_t frame, const Image& image);
  // The events since the last poll, each stamped when GLFW delivered it.
  // Pointer positions are in image pixels from the top left, as the browser
  // viewer sends them; a resize stays here (the master's viewport is the
  // image). Closing the window gives a Close event, once.
  std::vector<InputEvent> Poll();
  bool Closed() const { return closed_; }

 private:
  using Clock = std::chrono::steady_clock;

  void restoreContext();

  std::unique_ptr<RenderContext> context_;
  RenderContext* restore_;
  std::string title_;
  double windowWidth_, windowHeight_;  // the window's size, as its resizes say
  double imageWidth_, imageHeight_;    // the newest frame's size
  bool closed_ = false;
  // fps: the frames shown since `since_`, over at least half a second.
  Clock::time_point since_ = Clock::now();
  unsigned shown_ = 0;
  double fps_ = 0;
};

}  // namespace aura
