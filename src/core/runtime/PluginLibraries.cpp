#include "core/runtime/PluginLibraries.h"

#include <dlfcn.h>

#include <array>

#include "aura/Error.h"
#include "aura/sdk/Plugin.h"

namespace aura {

PluginLibraries::~PluginLibraries() {
  for (auto it = handles_.rbegin(); it != handles_.rend(); ++it) dlclose(*it);
}

void PluginLibraries::Load(const std::string& path, const std::string& configFile, ProcessorRegistry& registry) {
  auto fail = [&](const std::string& why) { throw ConfigError(configFile, 0, "Plugin.path", "", path + ": " + why); };
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) fail(std::string("cannot load: ") + dlerror());
  auto init = reinterpret_cast<AuraPluginInit>(dlsym(handle, "aura_plugin_init"));
  if (!init) {
    dlclose(handle);
    fail("not an Aura plugin (no aura_plugin_init; write AURA_PLUGIN from aura/sdk/Plugin.h)");
  }
  std::array<char, 512> error{};
  if (init(kProcessorApiVersion, &registry, error.data(), error.size()) != 0) {
    dlclose(handle);
    fail(std::string("refused: ") + error.data());
  }
  handles_.push_back(handle);
}

}  // namespace aura
