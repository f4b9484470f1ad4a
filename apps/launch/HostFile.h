// Host files: the machines aura-launch starts remote slaves on.
#pragma once

#include <string>
#include <vector>

#include "launch/LaunchError.h"

namespace aura {

// One line of a host file: a host and the number of slaves it takes per round.
struct HostSlots {
  std::string host;
  unsigned slots = 1;
  bool operator==(const HostSlots&) const = default;
};

// Host file syntax (as MPI's): one host per line, optionally "slots=K";
// '#' starts a comment; blank lines are skipped. Errors are
// "FILE:LINE: message"; an unreadable file or one without hosts is an error.
std::vector<HostSlots> ParseHostFile(const std::string& path);
std::vector<HostSlots> ParseHosts(const std::string& text, const std::string& fileName);

}  // namespace aura
