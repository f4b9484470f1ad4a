#include "core/config/AttributeRules.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <sstream>
#include <type_traits>

#include "aura/Error.h"
#include "core/compositing/StrategyTable.h"
#include "core/config/ValueText.h"

namespace aura {
namespace {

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

// A finite float in (min, max].
template <class Section>
ValueRule number(Section Config::*section, float Section::*field, float min, float max) {
  std::ostringstream expected;
  expected << "a number in (" << min << ", " << max << "]";
  return {expected.str(), [=](Config& config, const std::string& value) {
            float number = 0.0f;
            // NaN fails both comparisons.
            if (!parseFloat(value, number) || !(number > min && number <= max)) return false;
            config.*section.*field = number;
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

// The aura.cfg names of a table of the compositing layer (StrategyTable.h),
// in the table's order: the names are written there only.
template <class Table>
std::vector<std::string> namesOf(const Table& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.name);
  return names;
}

// host:port, split once into an Endpoint; an optional one takes "" as none.
template <class Section, class Field>
ValueRule endpoint(Section Config::*section, Field Section::*field) {
  constexpr bool optional = std::is_same_v<Field, std::optional<Endpoint>>;
  return {std::string(optional ? "empty or " : "") + "host:port with port in [1, 65535]",
          [=](Config& config, const std::string& value) {
            if (optional && value.empty()) {
              config.*section.*field = Field{};
              return true;
            }
            const std::optional<Endpoint> endpoint = SplitHostPort(value);
            if (!endpoint || !address(endpoint->host)) return false;
            config.*section.*field = *endpoint;
            return true;
          }};
}

ValueRule sparse() {
  return {oneOf(namesOf(SparseModes())), [](Config& config, const std::string& value) {
            const SparseInfo* mode = FindSparse(value);
            if (mode == nullptr) return false;
            config.sortLast.sparse = mode->sparse;
            return true;
          }};
}

ValueRule compress() {
  return {oneOf(namesOf(CompressModes())), [](Config& config, const std::string& value) {
            const CompressInfo* mode = FindCompress(value);
            if (mode == nullptr) return false;
            config.sortLast.compress = mode->compress;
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
      {"Server", "ars", endpoint(&C::server, &C::Server::ars)},
      {"Server", "bind",
       text(&C::server, &C::Server::bind, "a host name or address without spaces", address)},
      {"Server", "advertise",
       text(&C::server, &C::Server::advertise, "empty or a host name or address without spaces", noneOrAddress)},
      {"Server", "token", text(&C::server, &C::Server::token, "any text", anyText)},
      {"Server", "framesInFlight", integer(&C::server, &C::Server::framesInFlight, 1, 64)},
      {"Server", "timeoutMs", integer(&C::server, &C::Server::timeoutMs, 1, 3600000)},
      {"Server", "maxMessageBytes",
       integer(&C::server, &C::Server::maxMessageBytes, 1024, 1u << 31)},
      {"Server", "idleTimeoutMs", integer(&C::server, &C::Server::idleTimeoutMs, 0, 3600000)},
      {"Server", "maxConnections", integer(&C::server, &C::Server::maxConnections, 1, 65536)},
      {"Server", "forward", choice(&C::server, &C::Server::forward, {"chain", "tree"})},
      {"Server", "display", endpoint(&C::server, &C::Server::display)},
      {"Server", "tls", onOff(&C::server, &C::Server::tls)},
      {"Server", "certificate", text(&C::server, &C::Server::certificate, "a file path", anyText)},
      {"Server", "key", text(&C::server, &C::Server::key, "a file path", anyText)},
      {"Server", "ca", text(&C::server, &C::Server::ca, "a file path", anyText)},

      {"Renderer", "context",
       choice(&C::renderer, &C::Renderer::context, {"osmesa", "egl", "glfw"})},
      {"Renderer", "framebuffer",
       choice(&C::renderer, &C::Renderer::framebuffer, {"rgba8", "rgba16f", "rgba32f"})},
      {"Renderer", "method", choice(&C::renderer, &C::Renderer::method, {"raycast", "slicing"})},
      {"Renderer", "sampling", number(&C::renderer, &C::Renderer::sampling, 0.0f, 64.0f)},
      {"Renderer", "slices", integer(&C::renderer, &C::Renderer::slices, 0, 8192)},
      {"Renderer", "shading", onOff(&C::renderer, &C::Renderer::shading)},
      {"Renderer", "preIntegration", onOff(&C::renderer, &C::Renderer::preIntegration)},
      {"Renderer", "earlyTermination", number(&C::renderer, &C::Renderer::earlyTermination, 0.0f, 1.0f)},
      {"Renderer", "refinement", integer(&C::renderer, &C::Renderer::refinement, 1, 16)},
      {"Renderer", "emptySpaceSkipping", onOff(&C::renderer, &C::Renderer::emptySpaceSkipping)},
      {"Renderer", "jitter", onOff(&C::renderer, &C::Renderer::jitter)},
      {"Renderer", "background", background()},

      {"SortLast", "mode",
       choice(&C::sortLast, &C::SortLast::mode, namesOf(Strategies()))},
      {"SortLast", "premultiplied", onOff(&C::sortLast, &C::SortLast::premultiplied)},
      {"SortLast", "order", choice(&C::sortLast, &C::SortLast::order, {"bsp", "centroid"})},
      {"SortLast", "balance", choice(&C::sortLast, &C::SortLast::balance, {"off", "voxels", "blocks"})},
      {"SortLast", "compose", choice(&C::sortLast, &C::SortLast::compose, {"cpu", "gl"})},
      {"SortLast", "sparse", sparse()},
      {"SortLast", "compress", compress()},
      {"SortLast", "transport", choice(&C::sortLast, &C::SortLast::transport, {"tcp", "mpi"})},
      {"SortLast", "overlap", onOff(&C::sortLast, &C::SortLast::overlap)},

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

}  // namespace

[[noreturn]] void fail(const Origin& origin, const std::string& key, const std::string& value,
                       const std::string& expected) {
  throw ConfigError(origin.file, origin.line, key, value, expected);
}

[[noreturn]] void failValue(const Origin& origin, const std::string& key, const std::string& value,
                            const std::string& expected) {
  if (value.empty()) fail(origin, key, "", "empty value (expected " + expected + ")");
  fail(origin, key, value, expected);
}

std::string oneOf(const std::vector<std::string>& names) { return "one of: " + joined(names); }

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
  // A value from the API may hold one; every use of it as a C string (a
  // path, a pattern) would end there.
  if (value.find('\0') != std::string::npos)
    fail(origin, key, "", "a NUL byte in the value (expected " + found->value.expected + ")");
  if (!found->value.set(config, value)) failValue(origin, key, value, found->value.expected);
}

}  // namespace aura
