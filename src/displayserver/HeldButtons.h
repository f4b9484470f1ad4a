// The mouse buttons a viewer holds, so that one that goes away (a browser
// that leaves, a window that closes) mid-drag can release them: the master's
// trackball would otherwise stay in the drag.
#pragma once

#include <vector>

#include "aura/Event.h"

namespace aura {

class HeldButtons {
 public:
  // Notes a press or release, and a button's or motion's pointer position.
  void Track(const InputEvent& e);
  // A release of each held button at the last pointer position, stamped now;
  // none are held afterwards.
  std::vector<InputEvent> Release();

 private:
  unsigned held_ = 0;  // one bit per button (GLFW codes 0..7)
  double x_ = 0, y_ = 0;
};

}  // namespace aura
