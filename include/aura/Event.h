// Input events, delivered to the Application's React().
#pragma once

#include <cstdint>

namespace aura {

struct InputEvent {
  enum class Kind : std::uint8_t { Key, MouseButton, MouseMove, Scroll, Resize, Close };
  Kind kind = Kind::Key;
  int key = 0;        // GLFW key or button code
  int action = 0;     // 1 press, 0 release, 2 repeat
  int mods = 0;
  double x = 0, y = 0;  // cursor position, scroll offset, or new size
};

}  // namespace aura
