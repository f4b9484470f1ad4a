// Internal to the volume loaders: the text of their FileErrors and the
// parsing of header field values. Errors are FileErrors "<file>: <field>:
// expected <what>, got <what>".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace aura {

[[noreturn]] void throwFieldError(const std::string& file, const std::string& field,
                                  const std::string& expected, const std::string& got);
std::string quote(std::string_view s);  // "s" with non-printable bytes as \xNN
std::string numberText(float v);         // the shortest text that reads back as v

// Parses exactly n whitespace-separated numbers; nullopt on any other text.
std::optional<std::vector<double>> parseNumbers(std::string_view text, std::size_t n);
// Parses exactly 3 positive integers that fit a texture size.
std::optional<glm::uvec3> parseSize3(std::string_view text);
std::string_view trim(std::string_view s);
std::string lowerCase(std::string_view s);  // ASCII only, as the formats' keywords are
// A usable voxel spacing: positive, finite and within float's range.
bool isSpacing(double d);

}  // namespace aura
