#include "core/cluster/Advertise.h"

#include <arpa/inet.h>

#include <string_view>

#include "aura/Config.h"

namespace aura {
namespace {

std::string unbracketed(const std::string& host) {
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') return host.substr(1, host.size() - 2);
  return host;
}

}  // namespace

std::string AdvertisedHost(const Config& config) {
  if (!config.server.advertise.empty()) return config.server.advertise;
  const std::string& bind = config.server.bind;
  return IsWildcardAddress(bind) || IsLoopbackAddress(bind) ? std::string() : bind;
}

bool IsWildcardAddress(const std::string& host) {
  const std::string h = unbracketed(host);
  in_addr v4{};
  in6_addr v6{};
  if (::inet_pton(AF_INET, h.c_str(), &v4) == 1) return v4.s_addr == 0;
  if (::inet_pton(AF_INET6, h.c_str(), &v6) == 1) return IN6_IS_ADDR_UNSPECIFIED(&v6);
  return false;
}

bool IsLoopbackAddress(const std::string& host) {
  const std::string h = unbracketed(host);
  if (h == "localhost") return true;
  in_addr v4{};
  in6_addr v6{};
  if (::inet_pton(AF_INET, h.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  if (::inet_pton(AF_INET6, h.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

std::string PeerAddress(const std::string& peer) {
  const auto colon = peer.rfind(':');
  std::string address = colon == std::string::npos ? peer : peer.substr(0, colon);
  constexpr std::string_view kMapped = "::ffff:";
  if (address.size() > kMapped.size() && address.compare(0, kMapped.size(), kMapped) == 0 &&
      address.find('.') != std::string::npos)
    address.erase(0, kMapped.size());
  return address;
}

}  // namespace aura
