// The Communicator over MPI, for slaves that mpirun started: the pixels
// take MPI's own transport (shared memory within a node, the interconnect
// across nodes). Built only with AURA_WITH_MPI; docs/compositing/common.md
// has the message format and the waits.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/compositing/Communicator.h"

namespace aura {

// MPI has no timeouts, so nothing here blocks in MPI: a send is MPI_Isend,
// polled with MPI_Test until MPI moved it (receiving meanwhile, so partners
// that send to each other at once both get on; unlike TCP's, a long send
// so waits for the receiver to reach MPI), receives poll MPI_Improbe and
// MPI_Imrecv, each wait until the deadline. Every message carries one tag of our own
// and a trailer with the Communicator tag and frame; what arrives goes into
// a mailbox as the TCP path's does, so the strategies' tags and the frames
// need no MPI tag range. Not thread-safe (one thread at a time, as
// Communicator says; MPI is initialised with MPI_THREAD_SERIALIZED).
class MpiCommunicator final : public Communicator {
 public:
  struct Options {
    std::chrono::milliseconds timeout{5000};   // joining, send progress at the end, receive
    std::size_t maxMessageBytes = 512u << 20;  // largest incoming payload
  };

  // NetError unless this process runs under mpirun (its environment has
  // OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK) or MPI is initialised;
  // call it before anything waits on the other ranks.
  static void RequireMpiLaunch();

  // Initialises MPI unless the program did (and then finalises it when
  // destroyed), and checks that MPI's world is `size` ranks with this
  // process at `rank`: NetError naming both if not, or if the other ranks
  // do not join within the timeout.
  MpiCommunicator(int rank, int size, Options options);
  ~MpiCommunicator() override;

  struct Impl;  // internal

 private:
  void doSend(int rank, std::uint32_t tag, std::vector<std::byte> bytes) override;
  bool doReceive(int rank, std::uint32_t tag, std::chrono::milliseconds timeout,
                 std::vector<std::byte>& out) override;
  void doSetFrame(std::uint64_t frame) override;
  void doSetMonitor(PerformanceMonitor* monitor) override;

  std::unique_ptr<Impl> impl_;
};

}  // namespace aura
