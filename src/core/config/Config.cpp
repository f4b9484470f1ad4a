#include "aura/Config.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "aura/Error.h"
#include "core/config/AttributeRules.h"

namespace aura {

const ViewportConfig* Config::FindViewport(const std::string& type) const {
  for (const auto& viewport : viewports) {
    if (viewport.type == type) return &viewport;
  }
  return nullptr;
}

void ApplyOverride(Config& config, const std::string& assignment) {
  const std::string file = "command line";
  const Origin origin{file, 0};
  const auto equals = assignment.find('=');
  const auto dot = assignment.find('.');
  if (equals == assignment.npos || dot == assignment.npos || dot == 0 || dot + 1 >= equals) {
    fail(origin, assignment, "", "not in the form Tag.attribute=value");
  }
  const std::string tag = assignment.substr(0, dot);
  if (!isSingleTag(tag)) {
    const bool known =
        std::find(kRootChildren.begin(), kRootChildren.end(), tag) != kRootChildren.end();
    fail(origin, tag, "",
         std::string(known ? "cannot be set on the command line" : "unknown tag") +
             " (expected one of: " + joined(singleTags()) + ")");
  }
  setAttribute(config, tag, assignment.substr(dot + 1, equals - dot - 1),
               assignment.substr(equals + 1), origin);
  config.origins[assignment.substr(0, equals)] = 0;
}

std::string DefaultConfigPath() {
  if (const char* env = std::getenv("AURA_CONFIG")) return env;
  if (std::filesystem::exists("config/aura.cfg")) return "config/aura.cfg";
  return InstalledConfigPath();
}

std::string FramePath(const std::string& pattern, std::uint64_t frame) {
  const int n = int(frame);
  const int length = std::snprintf(nullptr, 0, pattern.c_str(), n);
  std::string path(std::size_t(length) + 1, '\0');
  std::snprintf(path.data(), path.size(), pattern.c_str(), n);
  path.resize(std::size_t(length));
  return path;
}

Config LoadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  Config config = LoadConfig(path.empty() ? DefaultConfigPath() : path);
  for (const auto& o : overrides) ApplyOverride(config, o);
  // aura-launch hands every process the session's token this way, so it
  // wins over the file and the command line.
  if (const char* token = std::getenv("AURA_TOKEN")) config.server.token = token;
  CheckTlsSettings(config);
  return config;
}

}  // namespace aura
