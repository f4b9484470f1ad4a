// The browser viewer's input messages: one text line per event, from the
// page's pointer, wheel and key handlers (docs/interactive.md):
//   down BUTTON X Y MODS | up BUTTON X Y MODS | move X Y | wheel STEPS | key CODE ACTION MODS
// BUTTON and CODE are GLFW codes (0 left, 1 right, 2 middle); X, Y are
// image pixels from the top left; STEPS > 0 zooms in.
#pragma once

#include <string>
#include <string_view>

#include "aura/Event.h"

namespace aura {

// The event of one line, its time left 0 for the caller to stamp. Throws
// DecodeError "viewer input: <what>" for anything else: unknown verbs, a
// wrong field count, numbers that are not finite or out of range.
InputEvent ParseViewerInput(std::string_view line);

}  // namespace aura
