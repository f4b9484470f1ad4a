// Processor plugins loaded with dlopen from the paths in aura.cfg.
#pragma once

#include <string>
#include <vector>

namespace aura {

class ProcessorRegistry;

// Keeps the libraries open for its lifetime: destroy it only after every
// processor and factory from them is gone.
class PluginLibraries {
 public:
  PluginLibraries() = default;
  PluginLibraries(const PluginLibraries&) = delete;
  PluginLibraries& operator=(const PluginLibraries&) = delete;
  ~PluginLibraries();

  // Loads path and calls its aura_plugin_init; every failure is a
  // ConfigError naming the config file, the path and the reason.
  void Load(const std::string& path, const std::string& configFile, ProcessorRegistry& registry);

 private:
  std::vector<void*> handles_;
};

}  // namespace aura
