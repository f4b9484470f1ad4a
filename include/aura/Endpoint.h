// A host:port address: the ARS and the display server in aura.cfg, and
// every address the cluster runtime connects to or lists.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace aura {

struct Endpoint {
  std::string host;
  std::uint16_t port = 0;
  std::string ToString() const;  // "host:port"
  friend bool operator==(const Endpoint&, const Endpoint&) = default;
};

// "host:port", split at the last colon (so an IPv6 host keeps its colons);
// nullopt unless the host is not empty and the port is digits in [1, 65535].
std::optional<Endpoint> SplitHostPort(std::string_view text);

}  // namespace aura
