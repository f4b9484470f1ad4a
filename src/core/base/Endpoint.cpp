#include "aura/Endpoint.h"

#include <charconv>
#include <system_error>

namespace aura {

std::string Endpoint::ToString() const { return host + ":" + std::to_string(port); }

std::optional<Endpoint> SplitHostPort(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == text.npos || colon == 0) return std::nullopt;
  const std::string_view digits = text.substr(colon + 1);
  unsigned long long port = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || port < 1 || port > 65535)
    return std::nullopt;
  return Endpoint{std::string(text.substr(0, colon)), std::uint16_t(port)};
}

}  // namespace aura
