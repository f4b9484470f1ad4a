// The Communicator between processes: TCP over aura::net::Connection, one
// connection per direction of a pair. docs/compositing/common.md has the
// wire format.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/compositing/Communicator.h"
#include "core/net/Connection.h"

namespace aura {

// TCP between ranks. Each rank listens (Port() is known once constructed,
// so it can be published) and connects lazily to a peer on the first Send
// to it; each direction of a pair has its own connection. Incoming
// connections are read by one thread each into a mailbox, so sends never
// wait for the peer's strategy to reach its receive (no deadlock when
// partners send to each other at once). Messages are net::MessageType::Pixels.
class TcpCommunicator final : public Communicator {
 public:
  struct Options {
    std::string listenAddress = "127.0.0.1";  // the address to bind
    std::uint16_t port = 0;                   // 0: an ephemeral port
    std::string token;                        // the session token every Hello carries
    std::chrono::milliseconds timeout{5000};  // connect, send progress and receive
    std::size_t maxMessageBytes = 512u << 20;  // largest incoming payload
    net::TlsPtr tls;                          // both directions over TLS; null: plain
  };

  // Binds (or takes `bound`, from ListenForPeers) and starts accepting;
  // NetError if the address cannot be bound.
  TcpCommunicator(int rank, int size, Options options, std::unique_ptr<net::Listener> bound = nullptr);
  // The listening socket alone, for a process that must publish its port
  // before it knows its rank (a slave registering with the ARS).
  static std::unique_ptr<net::Listener> ListenForPeers(const Options& options);
  ~TcpCommunicator() override;

  std::uint16_t Port() const;
  // Where each rank listens, indexed by rank (this rank's entry is unused);
  // before the first Send. UsageError if there are not Size() entries.
  void SetPeers(std::vector<Endpoint> peers);

  struct Impl;  // internal

 private:
  void doSend(int rank, std::uint32_t tag, std::vector<std::byte> bytes) override;
  bool doReceive(int rank, std::uint32_t tag, std::chrono::milliseconds timeout,
                 std::vector<std::byte>& out) override;
  void doSetFrame(std::uint64_t frame) override;
  void doSetMonitor(PerformanceMonitor* monitor) override;
  std::optional<double> doLinkRate(int rank) const override;

  std::unique_ptr<Impl> impl_;
};

}  // namespace aura
