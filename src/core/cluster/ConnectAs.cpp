#include "core/cluster/ConnectAs.h"

#include <chrono>

#include "aura/Config.h"

namespace aura {

net::Hello HelloAs(const Config& config, net::Role role, std::string name) {
  return net::Hello{net::kProtocolVersion, role, config.server.token, std::move(name)};
}

std::unique_ptr<net::Connection> ConnectAs(const Config& config, const Endpoint& to, net::Role role,
                                           const std::string& name) {
  return net::Connection::Connect(to.host, to.port, HelloAs(config, role, name),
                                  std::chrono::milliseconds(config.server.timeoutMs), config.server.maxMessageBytes);
}

}  // namespace aura
