// Reading aura.cfg: the XML document into a Config, tag by tag, with the
// line of every error. The single-valued tags go through AttributeRules.
#include "aura/Config.h"

#include <tinyxml2.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "aura/Error.h"
#include "core/config/AttributeRules.h"
#include "core/config/ValueText.h"

namespace aura {
namespace {

constexpr std::string_view kRootTag = "Aura";
const std::vector<std::string> kViewportTypes = {"default", "remote", "slave"};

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

}  // namespace aura
