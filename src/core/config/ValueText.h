// The lexical checks of aura.cfg values: strict integers and floats,
// addresses, host:port, printf patterns and lower_snake names. Each says
// only whether the text is well formed; AttributeRules.cpp says what was
// expected.
#pragma once

#include <string_view>

namespace aura {

// Strict: digits only, no sign, no spaces.
bool parseInteger(std::string_view text, unsigned long long& out);
bool parseFloat(std::string_view text, float& out);
bool anyText(std::string_view text);
// A host name or address: not empty, no spaces.
bool address(std::string_view text);
// host:port; the last colon splits, so an IPv6 host keeps its colons.
bool hostPort(std::string_view text);
bool noneOrHostPort(std::string_view text);
bool noneOrAddress(std::string_view text);
// A <Display output> pattern: exactly one integer conversion.
bool framePattern(std::string_view text);
// A <Performance output> pattern: exactly one %s.
bool rolePattern(std::string_view text);
// [a-z][a-z0-9_]*
bool lowerSnake(std::string_view name);

}  // namespace aura
