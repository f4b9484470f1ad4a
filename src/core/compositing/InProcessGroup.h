// n compositing ranks in one process, one thread each: the tests' Communicator.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "core/compositing/Communicator.h"

namespace aura {

// n ranks in one process (one thread per rank), sharing queues: a send moves
// the bytes into the receiver's queue, no copy.
class InProcessGroup {
 public:
  explicit InProcessGroup(int size, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
  ~InProcessGroup();
  InProcessGroup(const InProcessGroup&) = delete;
  InProcessGroup& operator=(const InProcessGroup&) = delete;

  int Size() const { return int(ranks_.size()); }
  Communicator& At(int rank);
  // What every rank's LinkRate() says from now on (default: nothing), as a
  // link of that many bytes per second would: for compress="auto" tests.
  // Before the ranks' threads start.
  void SetLinkRate(std::optional<double> bytesPerSecond);

  struct Shared;  // internal

 private:
  std::shared_ptr<Shared> shared_;
  std::vector<std::unique_ptr<Communicator>> ranks_;
};

}  // namespace aura
