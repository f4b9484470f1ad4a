// Blocking calls to the ARS for slaves and the master (docs/ars.md). The ARS
// address, token, timeout and message limit come from the Config.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/net/Connection.h"

namespace aura {

struct Config;

struct ArsRegistration {
  unsigned rank = 0;
  unsigned worldSize = 0;
  std::vector<Endpoint> table;  // every slave's listening address, by rank
  std::vector<Endpoint> pixels;  // every slave's compositing address, by rank (port 0: none)
  // Keep it open for the session: the ARS takes a closed connection as a
  // slave that left.
  std::unique_ptr<net::Connection> connection;
};

struct ArsAccessPoint {
  Endpoint endpoint;  // rank 0's listening address
  unsigned worldSize = 0;
};

class ArsClient {
 public:
  // Registers a slave listening on host:port, its compositing peers on
  // host:pixelPort (0: none) (rankHint -1: any rank), and
  // waits up to `wait` (default: Server.timeoutMs) for the session table.
  // An empty host asks the ARS to record the address this connection comes
  // from (the table then says where this slave is reached).
  // NetError if the ARS cannot be reached, refuses ("127.0.0.1:7700
  // (aura-ars) refused us: session full: 4 of 4 slaves registered") or the
  // table does not come in time.
  static ArsRegistration Register(const Config& config, const std::string& host, std::uint16_t port,
                                  int rankHint = -1, std::optional<std::chrono::milliseconds> wait = std::nullopt,
                                  std::uint16_t pixelPort = 0);
  // Asks for the access point, waiting up to `wait` (default:
  // Server.timeoutMs) for the session to complete.
  static ArsAccessPoint QueryAccessPoint(const Config& config,
                                         std::optional<std::chrono::milliseconds> wait = std::nullopt);
};

}  // namespace aura
