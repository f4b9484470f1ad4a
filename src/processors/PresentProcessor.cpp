#include "processors/PresentProcessor.h"

#include <cstdio>
#include <filesystem>
#include <string_view>
#include <system_error>

#include "aura/Environment.h"
#include "aura/Config.h"
#include "aura/Error.h"
#include "core/compositing/CpuCompositor.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/RenderTarget.h"
#include "core/gl/RenderContext.h"

namespace aura {
namespace {

// The pattern goes straight to snprintf, so it may hold exactly one integer
// conversion with flags and a width of at most two digits, and %% (as the
// config checks it; a Config built in code has not been checked).
bool framePattern(std::string_view pattern) {
  constexpr std::string_view kFlags = "-+ #0", kConversions = "diuxXo";
  int count = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (++i < pattern.size() && pattern[i] == '%') continue;
    while (i < pattern.size() && kFlags.find(pattern[i]) != kFlags.npos) ++i;
    const std::size_t digits = i;
    while (i < pattern.size() && pattern[i] >= '0' && pattern[i] <= '9') ++i;
    if (i - digits > 2 || i >= pattern.size() || kConversions.find(pattern[i]) == kConversions.npos)
      return false;
    ++count;
  }
  return count == 1;
}

}  // namespace

void PresentProcessor::doConfigure(ProcessorParams&, Environment& environment) {
  const Config& config = environment.GetConfig();
  window_ = config.display.mode == "window";
  pattern_ = config.display.output;
  const float* bg = config.renderer.background;
  background_ = Color(bg[0], bg[1], bg[2], bg[3]);
  if (!window_ && !framePattern(pattern_))
    throw ConfigError(config.file.empty() ? "aura.cfg" : config.file, 0, "Display.output", pattern_,
                      "a file pattern with exactly one integer conversion such as %04d");
}

void PresentProcessor::doProcess(Frame& frame) {
  if (!frame.image) frame.image = frame.target.ReadColor();
  // The finished frame goes over the background here, as at the display.
  CpuCompositor().OverBackground(*frame.image, background_);
  if (window_) {
    frame.environment.Context().Present(*frame.image);
    return;
  }
  const std::filesystem::path path = FramePath(pattern_, frame.number);
  if (path.has_parent_path()) {
    std::error_code error;
    std::filesystem::create_directories(path.parent_path(), error);
    if (error)
      throw FileError(path.parent_path().string() +
                      ": cannot create the folder for frames: " + error.message());
  }
  frame.image->WritePng(path.string());
}

}  // namespace aura
