#include "displayserver/HeldButtons.h"

namespace aura {

void HeldButtons::Track(const InputEvent& e) {
  if (e.kind == InputEvent::Kind::MouseButton && e.key >= 0 && e.key < 32)
    held_ = e.action ? held_ | (1u << e.key) : held_ & ~(1u << e.key);
  if (e.kind == InputEvent::Kind::MouseButton || e.kind == InputEvent::Kind::MouseMove) {
    x_ = e.x;
    y_ = e.y;
  }
}

std::vector<InputEvent> HeldButtons::Release() {
  std::vector<InputEvent> releases;
  for (int button = 0; held_ != 0; ++button, held_ >>= 1) {
    if (!(held_ & 1u)) continue;
    InputEvent e;
    e.kind = InputEvent::Kind::MouseButton;
    e.key = button;
    e.x = x_;
    e.y = y_;
    e.time = InputClock();
    releases.push_back(e);
  }
  return releases;
}

}  // namespace aura
