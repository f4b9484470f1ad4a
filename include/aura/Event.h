// Input events, delivered to the Application's React().
#pragma once

#include <chrono>
#include <cstdint>

namespace aura {

struct InputEvent {
  enum class Kind : std::uint8_t { Key, MouseButton, MouseMove, Scroll, Resize, Close };
  Kind kind = Kind::Key;
  int key = 0;        // GLFW key or button code
  int action = 0;     // 1 press, 0 release, 2 repeat
  int mods = 0;
  double x = 0, y = 0;  // cursor position, scroll offset, or new size
  // When it was taken: InputClock() of the process that took it (the
  // display's, for input at the display), so latency is measured there.
  double time = 0;
};

// Seconds of the monotonic clock the events' times are on.
inline double InputClock() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace aura
