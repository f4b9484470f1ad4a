#include "core/io/FieldText.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <limits>

#include "aura/Error.h"

namespace aura {
namespace {

std::vector<std::string_view> tokens(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != '\t') ++j;
    if (j > i) out.push_back(text.substr(i, j - i));
    i = j;
  }
  return out;
}

}  // namespace

void throwFieldError(const std::string& file, const std::string& field, const std::string& expected,
                     const std::string& got) {
  throw FileError(file + ": " + field + ": expected " + expected + ", got " + got);
}

std::string quote(std::string_view s) {
  std::string q = "\"";
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
      q += char(c);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      q += "\\x";
      q += kHex[c >> 4];
      q += kHex[c & 15];
    }
  }
  return q + "\"";
}

bool isSpacing(double d) { return d > 0.0 && d <= double(std::numeric_limits<float>::max()); }

std::string numberText(float v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string lowerCase(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::optional<std::vector<double>> parseNumbers(std::string_view text, std::size_t n) {
  const std::vector<std::string_view> t = tokens(trim(text));
  if (t.size() != n) return std::nullopt;
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [end, ec] = std::from_chars(t[i].data(), t[i].data() + t[i].size(), values[i]);
    if (ec != std::errc() || end != t[i].data() + t[i].size()) return std::nullopt;
  }
  return values;
}

std::optional<glm::uvec3> parseSize3(std::string_view text) {
  const std::vector<std::string_view> t = tokens(trim(text));
  if (t.size() != 3) return std::nullopt;
  glm::uvec3 size;
  for (int i = 0; i < 3; ++i) {
    const auto [end, ec] = std::from_chars(t[i].data(), t[i].data() + t[i].size(), size[i]);
    if (ec != std::errc() || end != t[i].data() + t[i].size() || size[i] == 0 ||
        size[i] > unsigned(std::numeric_limits<int>::max()))
      return std::nullopt;
  }
  return size;
}

}  // namespace aura
