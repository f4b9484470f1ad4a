#include "displayserver/WindowViewer.h"

#include <algorithm>
#include <cstdio>

#include "core/gl/Letterbox.h"
#include "core/gl/RenderContext.h"

namespace aura {

WindowViewer::WindowViewer(const Config& config, RenderContext* restore)
    : context_(CreateGlfwContext(config)),
      restore_(restore),
      title_(config.display.title),
      windowWidth_(config.display.width),
      windowHeight_(config.display.height),
      imageWidth_(config.display.width),
      imageHeight_(config.display.height) {
  context_->SetTitle(title_ + ": waiting for the first frame");
  restoreContext();
}

WindowViewer::~WindowViewer() = default;

void WindowViewer::Show(std::uint64_t frame, const Image& image) {
  if (closed_) return;
  imageWidth_ = image.Width();
  imageHeight_ = image.Height();
  ++shown_;
  const double seconds = std::chrono::duration<double>(Clock::now() - since_).count();
  if (seconds >= 0.5) {
    fps_ = shown_ / seconds;
    shown_ = 0;
    since_ = Clock::now();
  }
  char title[64];
  std::snprintf(title, sizeof title, ": frame %llu, %.1f fps", static_cast<unsigned long long>(frame), fps_);
  // Before the swap: for a moment the title names the frame about to show.
  context_->SetTitle(title_ + title);
  context_->Present(image);
  restoreContext();
}

std::vector<InputEvent> WindowViewer::Poll(double seenAt) {
  if (closed_) return {};
  std::vector<InputEvent> out;
  std::vector<InputEvent> events = context_->PollEvents();  // may show the last frame again
  restoreContext();
  for (InputEvent e : events) {
    if (seenAt > 0) e.time = std::min(e.time, seenAt);
    switch (e.kind) {
      case InputEvent::Kind::Resize:
        if (e.x > 0 && e.y > 0) {
          windowWidth_ = e.x;
          windowHeight_ = e.y;
        }
        continue;
      case InputEvent::Kind::MouseButton:
      case InputEvent::Kind::MouseMove:
        Letterbox::Fit(imageWidth_, imageHeight_, windowWidth_, windowHeight_)
            .ToImage(imageWidth_, imageHeight_, e.x, e.y);
        held_.Track(e);
        break;
      case InputEvent::Kind::Close:
        closed_ = true;
        for (const InputEvent& release : held_.Release()) out.push_back(release);
        break;
      default:
        break;
    }
    out.push_back(e);
    if (closed_) break;  // nothing after the close counts
  }
  return out;
}

int WindowViewer::EventFd() const { return context_->EventFd(); }

void WindowViewer::restoreContext() {
  if (restore_) restore_->MakeCurrent();
}

}  // namespace aura
