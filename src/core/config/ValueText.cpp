#include "core/config/ValueText.h"

#include <charconv>
#include <system_error>

namespace aura {
namespace {

bool hasSpace(std::string_view text) { return text.find_first_of(" \t\r\n") != text.npos; }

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

}  // namespace

bool parseInteger(std::string_view text, unsigned long long& out) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

bool parseFloat(std::string_view text, float& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

bool anyText(std::string_view) { return true; }

bool address(std::string_view text) { return !text.empty() && !hasSpace(text); }

bool hostPort(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == text.npos || !address(text.substr(0, colon))) return false;
  unsigned long long port = 0;
  return parseInteger(text.substr(colon + 1), port) && port >= 1 && port <= 65535;
}

bool noneOrHostPort(std::string_view text) { return text.empty() || hostPort(text); }

bool noneOrAddress(std::string_view text) { return text.empty() || address(text); }

bool framePattern(std::string_view text) { return singleConversion(text, "diuxXo", true); }
bool rolePattern(std::string_view text) { return singleConversion(text, "s", false); }

bool lowerSnake(std::string_view name) {
  if (name.empty() || name[0] < 'a' || name[0] > 'z') return false;
  for (const char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

}  // namespace aura
