// The rules of aura.cfg's single-valued tags (Display, Server, Renderer,
// SortLast, Performance): one row per attribute, saying what it expects and
// where in Config it goes. The XML reader (ConfigXml.cpp) and ApplyOverride
// (the --set overrides) both set attributes through setAttribute().
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "aura/Config.h"

namespace aura {

constexpr std::array<std::string_view, 7> kRootChildren = {
    "Display", "Server", "Renderer", "SortLast", "Viewport", "Plugin", "Performance"};

// Where a value came from, so that every error can name it.
struct Origin {
  const std::string& file;
  int line;
};

[[noreturn]] void fail(const Origin& origin, const std::string& key, const std::string& value,
                       const std::string& expected);
// ConfigError prints only `expected` when the value is empty, which would
// hide that the value was there but empty.
[[noreturn]] void failValue(const Origin& origin, const std::string& key, const std::string& value,
                            const std::string& expected);

template <class Names>
std::string joined(const Names& names) {
  std::string out;
  for (const auto& name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

std::string oneOf(const std::vector<std::string>& names);
std::string unknownAttribute(const std::vector<std::string>& allowed, std::string_view tag);

// The single-valued tags, in documentation order.
std::vector<std::string> singleTags();
bool isSingleTag(std::string_view tag);

// Checks `value` against the rule of tag.name and stores it; a ConfigError
// naming origin, key, value and what was expected if either is unknown or bad.
void setAttribute(Config& config, std::string_view tag, std::string_view name,
                  const std::string& value, const Origin& origin);

}  // namespace aura
