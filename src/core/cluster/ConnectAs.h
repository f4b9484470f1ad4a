// How every Aura process opens a connection to another: over TLS with
// Server tls="on", the Hello carries the session token of the config, and the connect, the hello and every
// later wait are bounded by Server.timeoutMs, every message by
// Server.maxMessageBytes.
#pragma once

#include <memory>
#include <string>

#include "aura/Endpoint.h"
#include "core/net/Connection.h"

namespace aura {

struct Config;

// The Hello this process introduces itself with (also what a listener
// answers and checks peers against).
net::Hello HelloAs(const Config& config, net::Role role, std::string name);

// The TLS context of Server tls/certificate/key/ca; null with tls="off".
// NetError if the files cannot be used (LoadConfig has checked them).
net::TlsPtr TlsOf(const Config& config);

// Connects to `to` as `role` named `name` (log lines: "slave 2") and
// completes the hello. NetError naming `to` if it cannot.
std::unique_ptr<net::Connection> ConnectAs(const Config& config, const Endpoint& to, net::Role role,
                                           const std::string& name);

}  // namespace aura
