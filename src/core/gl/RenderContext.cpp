#include "core/gl/RenderContext.h"

#include "aura/Error.h"
#include "aura/sdk/RenderTarget.h"

namespace aura {
namespace {

// As Config.cpp words it: ConfigError shows only `expected` for an empty value.
[[noreturn]] void badValue(const std::string& file, const std::string& key, const std::string& value,
                           const std::string& expected) {
  if (value.empty()) throw ConfigError(file, 0, key, "", "empty value (expected " + expected + ")");
  throw ConfigError(file, 0, key, value, expected);
}

}  // namespace

std::unique_ptr<RenderContext> RenderContext::Create(const Config& config) {
  const std::string& name = config.renderer.context;
  if (name == "osmesa") return CreateOSMesaContext(config);
  if (name == "egl") return CreateEGLContext(config);
  if (name == "glfw") return CreateGlfwContext(config);
  badValue(config.file.empty() ? "aura.cfg" : config.file, "Renderer.context", name,
           "one of: osmesa, egl, glfw");
}

RenderTarget::Format ParseRenderTargetFormat(const std::string& name) {
  if (name == "rgba8") return RenderTarget::Format::RGBA8;
  if (name == "rgba16f") return RenderTarget::Format::RGBA16F;
  if (name == "rgba32f") return RenderTarget::Format::RGBA32F;
  badValue("aura.cfg", "Renderer.framebuffer", name, "one of: rgba8, rgba16f, rgba32f");
}

}  // namespace aura
