#include "aura/Config.h"

#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>

#include "aura/Error.h"

namespace aura {
namespace {

constexpr std::string_view kRootTag = "Aura";
constexpr std::array<std::string_view, 7> kRootChildren = {
    "Display", "Server", "Renderer", "SortLast", "Viewport", "Plugin", "Performance"};
const std::vector<std::string> kViewportTypes = {"default", "remote", "slave"};

// Where a value came from, so that every error can name it.
struct Origin {
  const std::string& file;
  int line;
};

[[noreturn]] void fail(const Origin& origin, const std::string& key, const std::string& value,
                       const std::string& expected) {
  throw ConfigError(origin.file, origin.line, key, value, expected);
}

// ConfigError prints only `expected` when the value is empty, which would
// hide that the value was there but empty.
[[noreturn]] void failValue(const Origin& origin, const std::string& key, const std::string& value,
                            const std::string& expected) {
  if (value.empty()) fail(origin, key, "", "empty value (expected " + expected + ")");
  fail(origin, key, value, expected);
}

template <class Names>
std::string joined(const Names& names) {
  std::string out;
  for (const auto& name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

std::string oneOf(const std::vector<std::string>& names) { return "one of: " + joined(names); }

// Strict: digits only, no sign, no spaces.
bool parseInteger(std::string_view text, unsigned long long& out) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

bool parseFloat(std::string_view text, float& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

bool hasSpace(std::string_view text) { return text.find_first_of(" \t\r\n") != text.npos; }

bool anyText(std::string_view) { return true; }

bool address(std::string_view text) { return !text.empty() && !hasSpace(text); }

// host:port; the last colon splits, so an IPv6 host keeps its colons.
bool hostPort(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == text.npos || !address(text.substr(0, colon))) return false;
  unsigned long long port = 0;
  return parseInteger(text.substr(colon + 1), port) && port >= 1 && port <= 65535;
}

bool noneOrHostPort(std::string_view text) { return text.empty() || hostPort(text); }

bool noneOrAddress(std::string_view text) { return text.empty() || address(text); }

// True if `pattern` holds exactly one printf conversion among `conversions`
// (besides "%%"). The apps pass it straight to snprintf, so anything else
// (a stray %s, a length modifier, a huge width) would be undefined behaviour
// or a giant string; `formatting` allows flags, width and precision.
bool singleConversion(std::string_view pattern, std::string_view conversions, bool formatting) {
  constexpr std::string_view kFlags = "-+ #0";
  const auto digits = [&](std::size_t& i) {
    const std::size_t start = i;
    while (i < pattern.size() && pattern[i] >= '0' && pattern[i] <= '9') ++i;
    return i - start <= 2;
  };
  int count = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (++i < pattern.size() && pattern[i] == '%') continue;
    if (formatting) {
      while (i < pattern.size() && kFlags.find(pattern[i]) != kFlags.npos) ++i;
      if (!digits(i)) return false;
      if (i < pattern.size() && pattern[i] == '.' && !digits(++i)) return false;
    }
    if (i >= pattern.size() || conversions.find(pattern[i]) == conversions.npos) return false;
    ++count;
  }
  return count == 1;
}

bool framePattern(std::string_view text) { return singleConversion(text, "diuxXo", true); }
bool rolePattern(std::string_view text) { return singleConversion(text, "s", false); }

// How one attribute's value is checked and stored. `set` leaves the config
// untouched and returns false when the value is bad; `expected` says why.
struct ValueRule {
  std::string expected;
  std::function<bool(Config&, const std::string&)> set;
};

template <class Section>
ValueRule integer(Section Config::*section, unsigned Section::*field, unsigned min, unsigned max) {
  std::string expected = "an integer ";
  if (max == std::numeric_limits<unsigned>::max()) {
    expected += ">= " + std::to_string(min);
  } else {
    expected += "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  }
  return {expected, [=](Config& config, const std::string& value) {
            unsigned long long number = 0;
            if (!parseInteger(value, number) || number < min || number > max) return false;
            config.*section.*field = static_cast<unsigned>(number);
            return true;
          }};
}

template <class Section>
ValueRule choice(Section Config::*section, std::string Section::*field,
                 std::vector<std::string> allowed) {
  return {oneOf(allowed), [=](Config& config, const std::string& value) {
            if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) return false;
            config.*section.*field = value;
            return true;
          }};
}

// Only on/off: one spelling per meaning keeps configs greppable.
template <class Section>
ValueRule onOff(Section Config::*section, bool Section::*field) {
  return {oneOf({"on", "off"}), [=](Config& config, const std::string& value) {
            if (value != "on" && value != "off") return false;
            config.*section.*field = value == "on";
            return true;
          }};
}

template <class Section>
ValueRule text(Section Config::*section, std::string Section::*field, std::string expected,
               bool (*valid)(std::string_view)) {
  return {std::move(expected), [=](Config& config, const std::string& value) {
            if (!valid(value)) return false;
            config.*section.*field = value;
            return true;
          }};
}

ValueRule background() {
  return {"4 numbers in [0, 1]: red green blue alpha",
          [](Config& config, const std::string& value) {
            std::istringstream words(value);
            float rgba[4];
            std::string word;
            int count = 0;
            while (words >> word) {
              // NaN fails both comparisons, so it is rejected too.
              if (count == 4 || !parseFloat(word, rgba[count]) ||
                  !(rgba[count] >= 0.0f && rgba[count] <= 1.0f))
                return false;
              ++count;
            }
            if (count != 4) return false;
            std::copy(rgba, rgba + 4, config.renderer.background);
            return true;
          }};
}

struct AttributeRule {
  std::string_view tag;
  std::string_view name;
  ValueRule value;
};

// Every attribute of the single-valued tags, in documentation order. Both
// the file parser and ApplyOverride go through this table (setAttribute).
const std::vector<AttributeRule>& attributeRules() {
  using C = Config;
  static const std::vector<AttributeRule> rules = {
      {"Display", "width", integer(&C::display, &C::Display::width, 1, 16384)},
      {"Display", "height", integer(&C::display, &C::Display::height, 1, 16384)},
      {"Display", "mode", choice(&C::display, &C::Display::mode, {"headless", "window"})},
      {"Display", "output",
       text(&C::display, &C::Display::output,
            "a file pattern with exactly one integer conversion such as %04d", framePattern)},
      {"Display", "title", text(&C::display, &C::Display::title, "any text", anyText)},

      {"Server", "mode", choice(&C::server, &C::Server::mode, {"local", "remote"})},
      {"Server", "ars",
       text(&C::server, &C::Server::ars, "host:port with port in [1, 65535]", hostPort)},
      {"Server", "bind",
       text(&C::server, &C::Server::bind, "a host name or address without spaces", address)},
      {"Server", "advertise",
       text(&C::server, &C::Server::advertise, "empty or a host name or address without spaces", noneOrAddress)},
      {"Server", "token", text(&C::server, &C::Server::token, "any text", anyText)},
      {"Server", "framesInFlight", integer(&C::server, &C::Server::framesInFlight, 1, 64)},
      {"Server", "timeoutMs", integer(&C::server, &C::Server::timeoutMs, 1, 3600000)},
      {"Server", "maxMessageBytes",
       integer(&C::server, &C::Server::maxMessageBytes, 1024, 1u << 31)},
      {"Server", "forward", choice(&C::server, &C::Server::forward, {"chain", "tree"})},
      {"Server", "display",
       text(&C::server, &C::Server::display, "empty or host:port with port in [1, 65535]", noneOrHostPort)},

      {"Renderer", "context",
       choice(&C::renderer, &C::Renderer::context, {"osmesa", "egl", "glfw"})},
      {"Renderer", "framebuffer",
       choice(&C::renderer, &C::Renderer::framebuffer, {"rgba8", "rgba16f", "rgba32f"})},
      {"Renderer", "slices", integer(&C::renderer, &C::Renderer::slices, 1, 8192)},
      {"Renderer", "background", background()},

      {"SortLast", "mode",
       choice(&C::sortLast, &C::SortLast::mode,
              {"normal", "binaryswap", "stencil", "directsend", "pipeline"})},
      {"SortLast", "premultiplied", onOff(&C::sortLast, &C::SortLast::premultiplied)},
      {"SortLast", "order", choice(&C::sortLast, &C::SortLast::order, {"bsp", "centroid"})},
      {"SortLast", "compose", choice(&C::sortLast, &C::SortLast::compose, {"cpu", "gl"})},
      {"SortLast", "sparse", choice(&C::sortLast, &C::SortLast::sparse, {"off", "rect", "rle"})},

      {"Performance", "enabled", onOff(&C::performance, &C::Performance::enabled)},
      {"Performance", "interval",
       integer(&C::performance, &C::Performance::interval, 1,
               std::numeric_limits<unsigned>::max())},
      {"Performance", "output",
       text(&C::performance, &C::Performance::output, "a file pattern with exactly one %s",
            rolePattern)},
  };
  return rules;
}

std::vector<std::string> singleTags() {
  std::vector<std::string> tags;
  for (const auto& rule : attributeRules()) {
    if (tags.empty() || tags.back() != rule.tag) tags.emplace_back(rule.tag);
  }
  return tags;
}

bool isSingleTag(std::string_view tag) {
  const auto tags = singleTags();
  return std::find(tags.begin(), tags.end(), tag) != tags.end();
}

std::string unknownAttribute(const std::vector<std::string>& allowed, std::string_view tag) {
  if (allowed.empty()) return "unknown attribute (" + std::string(tag) + " has no attributes)";
  return "unknown attribute (expected " + oneOf(allowed) + ")";
}

void setAttribute(Config& config, std::string_view tag, std::string_view name,
                  const std::string& value, const Origin& origin) {
  const std::string key = std::string(tag) + "." + std::string(name);
  const AttributeRule* found = nullptr;
  std::vector<std::string> names;
  for (const auto& rule : attributeRules()) {
    if (rule.tag != tag) continue;
    names.emplace_back(rule.name);
    if (rule.name == name) found = &rule;
  }
  if (found == nullptr) fail(origin, key, "", unknownAttribute(names, tag));
  if (!found->value.set(config, value)) failValue(origin, key, value, found->value.expected);
}

bool lowerSnake(std::string_view name) {
  if (name.empty() || name[0] < 'a' || name[0] > 'z') return false;
  for (const char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

class Parser {
 public:
  explicit Parser(const std::string& file) : file_(file) { config_.file = file; }

  Config parse(const std::string& text) {
    tinyxml2::XMLDocument document;
    if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      fail({file_, document.ErrorLineNum()}, "XML", "", syntaxError(document));
    }
    const tinyxml2::XMLElement* root = nullptr;
    forEachChild(document, "the document", [&](const tinyxml2::XMLElement& element) {
      if (root != nullptr) {
        fail(at(element), element.Name(), "", "second root tag (expected a single Aura)");
      }
      root = &element;
    });
    // tinyxml2 accepts a document that holds only comments.
    if (root == nullptr) fail({file_, 0}, "Aura", "", "missing root tag (expected Aura)");
    if (root->Name() != kRootTag) {
      fail(at(*root), root->Name(), "", "wrong root tag (expected Aura)");
    }
    checkAttributes(*root, {});
    forEachChild(*root, "Aura", [&](const tinyxml2::XMLElement& element) { parseTag(element); });
    return std::move(config_);
  }

 private:
  Origin at(const tinyxml2::XMLNode& node) const { return {file_, node.GetLineNum()}; }

  // tinyxml2's ErrorStr() repeats the error name and line before ": "; keep
  // the name and the detail after it.
  static std::string syntaxError(const tinyxml2::XMLDocument& document) {
    std::string message = std::string("syntax error ") + document.ErrorName();
    const std::string full = document.ErrorStr();
    const auto detail = full.find(": ");
    if (detail != full.npos) message += " (" + full.substr(detail + 2) + ")";
    return message;
  }

  // Calls `visit` for each child element; comments and declarations are
  // skipped and text is an error, because it would be silently ignored.
  template <class Visit>
  void forEachChild(const tinyxml2::XMLNode& parent, std::string_view parentName,
                    Visit visit) const {
    for (auto* node = parent.FirstChild(); node != nullptr; node = node->NextSibling()) {
      if (const auto* element = node->ToElement()) {
        visit(*element);
      } else if (node->ToText() != nullptr) {
        fail(at(*node), std::string(parentName), "", "unexpected text (expected only tags)");
      }
    }
  }

  void noChildren(const tinyxml2::XMLElement& element) const {
    forEachChild(element, element.Name(), [&](const tinyxml2::XMLElement& child) {
      fail(at(child), child.Name(), "",
           std::string("unknown tag (") + element.Name() + " has no child tags)");
    });
  }

  void checkAttributes(const tinyxml2::XMLElement& element,
                       const std::vector<std::string>& allowed) const {
    for (auto* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
      if (std::find(allowed.begin(), allowed.end(), a->Name()) == allowed.end()) {
        fail(at(element), std::string(element.Name()) + "." + a->Name(), "",
             unknownAttribute(allowed, element.Name()));
      }
    }
  }

  void parseTag(const tinyxml2::XMLElement& element) {
    const std::string_view name = element.Name();
    if (name == "Viewport") {
      parseViewport(element);
    } else if (name == "Plugin") {
      parsePlugin(element);
    } else if (isSingleTag(name)) {
      parseSingle(element);
    } else {
      fail(at(element), element.Name(), "",
           "unknown tag (expected one of: " + joined(kRootChildren) + ")");
    }
  }

  void parseSingle(const tinyxml2::XMLElement& element) {
    const auto [first, inserted] = firstLines_.emplace(element.Name(), element.GetLineNum());
    if (!inserted) {
      fail(at(element), element.Name(), "",
           "duplicate tag (first at line " + std::to_string(first->second) + ")");
    }
    for (auto* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
      setAttribute(config_, element.Name(), a->Name(), a->Value(), at(element));
      config_.origins[std::string(element.Name()) + "." + a->Name()] = element.GetLineNum();
    }
    noChildren(element);
  }

  void parseViewport(const tinyxml2::XMLElement& element) {
    checkAttributes(element, {"type"});
    ViewportConfig viewport;
    viewport.line = element.GetLineNum();
    if (const char* type = element.Attribute("type")) {
      if (std::find(kViewportTypes.begin(), kViewportTypes.end(), type) == kViewportTypes.end()) {
        failValue(at(element), "Viewport.type", type, oneOf(kViewportTypes));
      }
      viewport.type = type;
    }
    if (const auto* other = config_.FindViewport(viewport.type)) {
      fail(at(element), "Viewport.type", "",
           "duplicate viewport \"" + viewport.type + "\" (first at line " +
               std::to_string(other->line) + ")");
    }
    forEachChild(element, "Viewport", [&](const tinyxml2::XMLElement& child) {
      if (std::string_view(child.Name()) != "Processor") {
        fail(at(child), child.Name(), "", "unknown tag (expected one of: Processor)");
      }
      viewport.processors.push_back(parseProcessor(child));
    });
    if (viewport.processors.empty()) {
      fail(at(element), "Viewport", "", "needs at least one Processor");
    }
    config_.viewports.push_back(std::move(viewport));
  }

  ProcessorConfig parseProcessor(const tinyxml2::XMLElement& element) const {
    ProcessorConfig processor;
    processor.file = file_;
    processor.line = element.GetLineNum();
    const char* name = element.Attribute("name");
    if (name == nullptr) {
      fail(at(element), "Processor.name", "",
           "missing attribute (expected a lower_snake processor name)");
    }
    if (!lowerSnake(name)) {
      failValue(at(element), "Processor.name", name, "a lower_snake name: [a-z][a-z0-9_]*");
    }
    processor.name = name;
    // The processor validates its own parameters when it is configured.
    for (auto* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
      if (std::string_view(a->Name()) != "name") processor.params[a->Name()] = a->Value();
    }
    noChildren(element);
    return processor;
  }

  void parsePlugin(const tinyxml2::XMLElement& element) {
    checkAttributes(element, {"path"});
    const char* path = element.Attribute("path");
    if (path == nullptr) {
      fail(at(element), "Plugin.path", "", "missing attribute (expected a shared library path)");
    }
    if (*path == '\0') failValue(at(element), "Plugin.path", path, "a shared library path");
    noChildren(element);
    // Absolute, so that dlopen neither depends on the working directory nor
    // searches the library path for a bare file name.
    const auto folder = std::filesystem::path(file_).parent_path();
    config_.plugins.push_back(std::filesystem::absolute(folder / path).lexically_normal().string());
  }

  const std::string& file_;
  Config config_;
  std::map<std::string, int> firstLines_;  // single-valued tag -> line of its first use
};

}  // namespace

const ViewportConfig* Config::FindViewport(const std::string& type) const {
  for (const auto& viewport : viewports) {
    if (viewport.type == type) return &viewport;
  }
  return nullptr;
}

Config ParseConfig(const std::string& text, const std::string& fileName) {
  return Parser(fileName).parse(text);
}

Config LoadConfig(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  // A folder opens fine on Linux and then fails to read.
  if (!in || std::filesystem::is_directory(path)) {
    throw ConfigError(path, 0, "file", "", "cannot open file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseConfig(text.str(), path);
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
  return config;
}

}  // namespace aura
