// A slave's place in the cluster: its rank and the session table from the
// ARS, and the connections of the forwarding tree (upstream to the master or
// the parent slave, downstream to its children). The Receive and Forward
// processors and aura-slave's frame loop share it.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aura/Config.h"
#include "core/cluster/FramePackets.h"
#include "core/cluster/ArsClient.h"
#include "core/compositing/Communicator.h"
#include "core/net/Connection.h"

namespace aura {

// Forwarding topologies (Server forward): "chain" passes the scene rank 0 ->
// 1 -> 2 ...; "tree" is a binary heap (children 2r+1, 2r+2), depth
// ceil(log2(n + 1)).
std::vector<unsigned> ForwardChildren(unsigned rank, unsigned worldSize, const std::string& topology);
std::optional<unsigned> ForwardParent(unsigned rank, const std::string& topology);

// A rank that stops waiting (Server.timeoutMs) reports why upstream; whoever
// waits on it waits this much longer, so that the report naming the peer it
// lost arrives before that wait ends and blames the reporter instead: the
// master on rank 0 waits timeoutMs + kReportMargin, a slave on its parent
// timeoutMs + UpstreamMargin (kReportMargin per hop between it and rank 0).
inline constexpr std::chrono::milliseconds kReportMargin{750};
std::chrono::milliseconds UpstreamMargin(unsigned rank, const std::string& topology);

class ClusterSession {
 public:
  struct Child {
    unsigned rank;
    std::unique_ptr<net::Connection> connection;
  };

  // Listens on Server.bind (two ephemeral ports: the forwarding tree and the
  // compositing peers), registers both with the ARS under AdvertisedHost()
  // (rank hint -1: any), waits for the session table, connects to its children and
  // accepts its upstream: the master for rank 0, the parent slave otherwise.
  // Peers that fail the hello are logged and refused meanwhile. NetError on
  // any failure or timeout. With SortLast transport="mpi" the compositing
  // peers are MPI's ranks instead (no second port): this process must run
  // under mpirun, and its MPI rank must be the ARS's (aura-slave passes MPI's
  // rank as the hint), else a NetError says which.
  static std::unique_ptr<ClusterSession> Join(const Config& config, int rankHint);

  unsigned Rank() const { return rank_; }
  unsigned WorldSize() const { return unsigned(table_.size()); }
  const std::vector<Endpoint>& Table() const { return table_; }
  const std::vector<Child>& Children() const { return children_; }
  // The direct links to every other rank that compositing strategies use.
  Communicator& Peers() { return *peers_; }

  // The next message from upstream (a SceneUpdate or a Bye); it stays
  // current until the next call.
  const net::Message& ReceiveFromUpstream();
  // The next message from upstream without consuming it: the following
  // ReceiveFromUpstream() returns it (aura-slave reads the frame size so).
  const net::Message& PeekUpstream();
  const net::Message& Current() const { return current_; }
  void ForwardCurrent();  // to every child, as received

  // What this rank's replica hashed to after applying the current update.
  void SetReplicaHash(std::uint64_t hash) { replicaHash_ = hash; }
  // This frame's visibility order of the bricks, ranks back to front, as
  // sort_last computed it from the camera (identical on every rank).
  void SetVisibility(std::vector<unsigned> order) { visibility_ = std::move(order); }
  const std::vector<unsigned>& Visibility() const { return visibility_; }
  // Waits for every child's FrameDone of `frame`, then sends this subtree's
  // reports upstream. A child that closed or failed is a NetError naming its rank.
  void FinishFrame(std::uint64_t frame);
  // Passes a Bye down the tree and closes everything.
  void SayGoodbye();
  // Best effort: tells upstream, and the display server if this rank has
  // a connection to it, why this rank stops (the display names the rank a
  // failing peer timed out on, which may be a frozen one it cannot see).
  void ReportError(const std::string& what);
  // This rank's connection to the display server (send_buffer's tiles), made
  // by the first call (ConnectAs to `display`). The session holds it, so that
  // ReportError still reaches the display once the processors are gone.
  net::Connection& Display(const Config& config, const Endpoint& display);

  std::uint64_t BytesSent() const;
  std::uint64_t BytesReceived() const;
  // Counts the bytes of every link (tree and compositing peers) in
  // `monitor`, and times the peers' sends and receives; null: off.
  void SetMonitor(PerformanceMonitor* monitor);

 private:
  ClusterSession() = default;

  unsigned rank_ = 0;
  std::vector<Endpoint> table_;
  std::unique_ptr<net::Listener> listener_;
  ArsRegistration registration_;  // keeps the ARS connection open for the session
  std::unique_ptr<net::Connection> upstream_;
  std::unique_ptr<net::Connection> display_;
  std::vector<Child> children_;
  std::unique_ptr<Communicator> peers_;  // TcpCommunicator or MpiCommunicator
  net::Message current_;
  bool peeked_ = false;  // current_ is the next message, not yet received
  std::uint64_t replicaHash_ = 0;
  std::vector<unsigned> visibility_;
};

}  // namespace aura
