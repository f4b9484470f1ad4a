// The error of aura-launch's logic.
#pragma once

#include <stdexcept>

namespace aura {

// Bad launcher input or a failed start (options, host file, missing program,
// ARS start-up). what() is the message without the "aura-launch: " prefix.
class LaunchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aura
