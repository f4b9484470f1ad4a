// Which address a slave puts in the session table (docs/ars.md): where its
// peers (the master, its forwarding-tree neighbours, the compositing peers)
// reach it, as opposed to the address it binds.
#pragma once

#include <string>

namespace aura {

struct Config;

// The host a slave sends in its Register: Server.advertise when set; else ""
// (the ARS records the address the registration comes from) when Server.bind
// is a wildcard or loopback address; else Server.bind.
std::string AdvertisedHost(const Config& config);

// An unspecified address, which can be bound but not connected to:
// "0.0.0.0", "::", "[::]" (not "": that asks for the source address).
bool IsWildcardAddress(const std::string& host);
// "localhost", 127.0.0.0/8, "::1" and "[::1]".
bool IsLoopbackAddress(const std::string& host);

// The address part of a peer as net::Session::Peer() writes it
// ("10.0.0.7:45012", "::ffff:10.0.0.7:45012", "::1:45012"); an IPv4
// address mapped into IPv6 is given as IPv4.
std::string PeerAddress(const std::string& peer);

}  // namespace aura
