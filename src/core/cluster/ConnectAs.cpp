#include "core/cluster/ConnectAs.h"

#include <chrono>

#include "aura/Config.h"

namespace aura {

net::Hello HelloAs(const Config& config, net::Role role, std::string name) {
  return net::Hello{net::kProtocolVersion, role, config.server.token, std::move(name)};
}

net::TlsPtr TlsOf(const Config& config) {
  const Config::Server& s = config.server;
  if (!s.tls) return nullptr;
  return net::TlsContext::Load({s.certificate, s.key, s.ca});
}

std::unique_ptr<net::Connection> ConnectAs(const Config& config, const Endpoint& to, net::Role role,
                                           const std::string& name) {
  return net::Connection::Connect(to.host, to.port, HelloAs(config, role, name),
                                  std::chrono::milliseconds(config.server.timeoutMs), config.server.maxMessageBytes,
                                  TlsOf(config));
}

}  // namespace aura
