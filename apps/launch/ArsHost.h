// aura-launch's check of --ars-host, the name under which the remote slaves
// of a host file reach the ARS and the display server on this machine.
#pragma once

#include <string>

namespace aura {

// Throws LaunchError unless `name` resolves to an address of this machine
// that is not loopback, e.g. "--ars-host node9 (192.0.2.1) is not an address
// of this machine; ...". Run before anything starts: a wrong name would
// otherwise show only as slaves that time out.
void CheckArsHost(const std::string& name);

}  // namespace aura
