// A screenshot (the KeyReactor's S, Application::RequestScreenshot): the
// frame as screenshot_NNNN.png in the folder of the <Display output>
// pattern, written by the process that has the frame: the app with Server
// mode="local", else the display server, which has the composited frame.
#pragma once

#include <cstdint>
#include <string>

#include "aura/Image.h"

namespace aura {

// The line to log: "screenshot: PATH", or "screenshot: " and why it failed
// (a failed screenshot does not end the session).
std::string WriteScreenshot(const Image& image, const std::string& outputPattern, std::uint64_t frame);

}  // namespace aura
