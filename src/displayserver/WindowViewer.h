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
#include "displayserver/HeldButtons.h"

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
  // The events since the last poll, each stamped when GLFW delivered it or
  // at `seenAt` (InputClock), when input was seen waiting since the last
  // poll (EventFd readable), if that is earlier. Pointer positions are in
  // image pixels from the top left, as the browser viewer sends them, mapped
  // through the letterbox (Letterbox.h: over a bar, clamped to the image's
  // edge); a resize stays here (the master's viewport is the image).
  // Closing the window gives a release of each button still held, then a
  // Close event, once.
  std::vector<InputEvent> Poll(double seenAt = 0);
  bool Closed() const { return closed_; }
  // Readable when input waits for Poll (the X connection); -1 if unknown.
  int EventFd() const;

 private:
  using Clock = std::chrono::steady_clock;

  void restoreContext();

  std::unique_ptr<RenderContext> context_;
  RenderContext* restore_;
  std::string title_;
  double windowWidth_, windowHeight_;  // the window's size, as its resizes say
  double imageWidth_, imageHeight_;    // the newest frame's size
  HeldButtons held_;  // released before the Close: no drag outlives the window
  bool closed_ = false;
  // fps: the frames shown since `since_`, over at least half a second.
  Clock::time_point since_ = Clock::now();
  unsigned shown_ = 0;
  double fps_ = 0;
};

}  // namespace aura
