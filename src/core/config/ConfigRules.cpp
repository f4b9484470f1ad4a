// The rules between settings, which the parser (one attribute at a time)
// cannot check: errors that must come before any GL call, and settings the
// processor chains never read, which would be a silent no-op: warnings.
#include <algorithm>
#include <string>
#include <vector>

#include "aura/Config.h"
#include "aura/Error.h"
#include "core/net/TlsContext.h"

namespace aura {
namespace {

struct Where {
  std::string file;
  int line;
};

// Where `key` ("Tag.attribute") was set: its line in the file, or the
// command line; the file itself for a default.
Where whereSet(const Config& config, const std::string& key) {
  const std::string file = config.file.empty() ? "aura.cfg" : config.file;
  const auto it = config.origins.find(key);
  if (it == config.origins.end()) return {file, 0};
  return it->second == 0 ? Where{"command line", 0} : Where{file, it->second};
}

// Of two settings that break a rule together, the one set last: the
// command line after the file, a later line after an earlier one.
Where blame(const Config& config, const std::string& a, const std::string& b) {
  const Where wa = whereSet(config, a), wb = whereSet(config, b);
  const auto rank = [&](const std::string& key) {
    const auto it = config.origins.find(key);
    return it == config.origins.end() ? -1 : it->second == 0 ? 1 << 30 : it->second;
  };
  return rank(a) >= rank(b) ? wa : wb;
}

bool hasProcessor(const ViewportConfig& viewport, const std::string& name) {
  return std::any_of(viewport.processors.begin(), viewport.processors.end(),
                     [&](const ProcessorConfig& p) { return p.name == name; });
}

}  // namespace

void CheckTlsSettings(const Config& config) {
  const Config::Server& s = config.server;
  if (!s.tls) return;
  for (const auto& [name, path] : {std::pair{"certificate", &s.certificate}, {"key", &s.key}, {"ca", &s.ca}}) {
    if (!path->empty()) continue;
    const Where w = whereSet(config, "Server.tls");
    throw ConfigError(w.file, w.line, "Server.tls", "",
                      std::string("\"on\" needs Server ") + name +
                          "=\"PATH\" too (a PEM file; scripts/make-test-certificates.sh makes a test set)");
  }
  try {
    net::TlsContext::Load({s.certificate, s.key, s.ca});
  } catch (const net::TlsFileError& e) {
    const Where w = whereSet(config, e.attribute);
    throw ConfigError(w.file, w.line, e.attribute, "", e.what());
  }
}

void CheckConfigRules(const Config& config) {
  if (config.display.mode == "window" && config.renderer.context != "glfw") {
    const Where w = blame(config, "Display.mode", "Renderer.context");
    throw ConfigError(w.file, w.line, "Display.mode", "window",
                      "Renderer context=\"glfw\" for a window (it is \"" + config.renderer.context +
                          "\", which renders off-screen); or mode=\"headless\"");
  }
  if (config.sortLast.transport == "mpi" && !AURA_WITH_MPI) {
    const Where w = whereSet(config, "SortLast.transport");
    throw ConfigError(w.file, w.line, "SortLast.transport", "mpi",
                      "\"tcp\": this Aura was built without MPI (install libopenmpi-dev and configure with "
                      "-DAURA_WITH_MPI=ON)");
  }
  if (config.sortLast.overlap && config.sortLast.compose == "gl") {
    const Where w = blame(config, "SortLast.overlap", "SortLast.compose");
    throw ConfigError(w.file, w.line, "SortLast.overlap", "on",
                      "compose=\"cpu\": overlap composites on a thread of its own, which has no GL context; or "
                      "overlap=\"off\"");
  }
  // The render target holds RGBA32F for rgba8 and rgba32f (GLRenderTarget).
  const std::uint64_t bytesPerPixel = config.renderer.framebuffer == "rgba16f" ? 8 : 16;
  const std::uint64_t bytes = std::uint64_t(config.display.width) * config.display.height * bytesPerPixel;
  if (bytes > kMaxRenderTargetBytes) {
    const Where w = blame(config, "Display.width", "Display.height");
    throw ConfigError(w.file, w.line, "Display.width",
                      std::to_string(config.display.width) + "x" + std::to_string(config.display.height),
                      "a frame whose render target fits 1 GiB: width x height x " + std::to_string(bytesPerPixel) +
                          " bytes (Renderer framebuffer \"" + config.renderer.framebuffer + "\"), e.g. " +
                          (bytesPerPixel == 8 ? "16384x8192" : "8192x8192"));
  }
}

std::vector<std::string> IneffectiveSettings(const Config& config) {
  std::vector<std::string> warnings;
  // <SortLast> is read by sort_last (order) and send_buffer (the rest), in
  // the slave chain; without both there is no sort-last compositing.
  const ViewportConfig* slave = config.FindViewport("slave");
  if (!slave || (hasProcessor(*slave, "sort_last") && hasProcessor(*slave, "send_buffer"))) return warnings;
  const std::string file = config.file.empty() ? "aura.cfg" : config.file;
  const std::string why = " has no effect: the slave chain (" + file + ":" + std::to_string(slave->line) +
                          ") has no sort_last before and send_buffer after opengl (see config/aura.cfg)";
  int tagLine = 0;
  std::vector<std::string> fromCommandLine;
  for (const auto& [key, line] : config.origins) {
    if (key.rfind("SortLast.", 0) != 0) continue;
    if (line == 0) fromCommandLine.push_back(key);
    else if (tagLine == 0) tagLine = line;
  }
  if (tagLine > 0) warnings.push_back(file + ":" + std::to_string(tagLine) + ": warning: SortLast" + why);
  for (const auto& key : fromCommandLine) warnings.push_back("command line: warning: " + key + why);
  return warnings;
}

}  // namespace aura
