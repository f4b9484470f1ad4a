#include "core/cluster/ClusterSession.h"

#include <chrono>
#include <iostream>

#include "core/cluster/Advertise.h"
#include "core/cluster/ConnectAs.h"
#include "core/compositing/TcpCommunicator.h"
#if AURA_WITH_MPI
#include "core/compositing/MpiCommunicator.h"
#endif

namespace aura {
namespace {

using std::chrono::milliseconds;

}  // namespace

std::vector<unsigned> ForwardChildren(unsigned rank, unsigned worldSize, const std::string& topology) {
  std::vector<unsigned> out;
  if (topology == "chain") {
    if (rank + 1 < worldSize) out.push_back(rank + 1);
  } else {
    for (unsigned c : {2 * rank + 1, 2 * rank + 2})
      if (c < worldSize) out.push_back(c);
  }
  return out;
}

std::optional<unsigned> ForwardParent(unsigned rank, const std::string& topology) {
  if (rank == 0) return std::nullopt;
  return topology == "chain" ? rank - 1 : (rank - 1) / 2;
}

std::chrono::milliseconds UpstreamMargin(unsigned rank, const std::string& topology) {
  std::chrono::milliseconds margin{0};
  for (auto parent = ForwardParent(rank, topology); parent; parent = ForwardParent(*parent, topology))
    margin += kReportMargin;
  return margin;
}

std::unique_ptr<ClusterSession> ClusterSession::Join(const Config& config, int rankHint) {
  const milliseconds timeout(config.server.timeoutMs);
  std::unique_ptr<ClusterSession> s(new ClusterSession());
  s->listener_ = std::make_unique<net::Listener>(
      config.server.bind, 0, HelloAs(config, net::Role::Slave, "slave"), std::vector<net::Role>{net::Role::Master, net::Role::Slave},
      timeout, config.server.maxMessageBytes, TlsOf(config));
  // Before the ARS counts this slave in: a build without MPI, or no mpirun.
  const bool mpi = config.sortLast.transport == "mpi";
  if (mpi) CheckConfigRules(config);
#if AURA_WITH_MPI
  if (mpi) MpiCommunicator::RequireMpiLaunch();
#endif
  // The compositing listener is bound before registering: its port goes
  // in the session table, so every rank can reach every other directly.
  TcpCommunicator::Options peerOptions;
  peerOptions.listenAddress = config.server.bind;
  peerOptions.token = config.server.token;
  peerOptions.timeout = timeout;
  peerOptions.maxMessageBytes = config.server.maxMessageBytes;
  peerOptions.tls = TlsOf(config);
  std::unique_ptr<net::Listener> pixelListener;
  if (!mpi) pixelListener = TcpCommunicator::ListenForPeers(peerOptions);
  s->registration_ = ArsClient::Register(config, AdvertisedHost(config), s->listener_->Port(), rankHint,
                                         std::nullopt, pixelListener ? pixelListener->Port() : 0);
  s->rank_ = s->registration_.rank;
  s->table_ = s->registration_.table;
  if (mpi) {
#if AURA_WITH_MPI
    s->peers_ = std::make_unique<MpiCommunicator>(int(s->rank_), int(s->WorldSize()),
                                                  MpiCommunicator::Options{timeout, config.server.maxMessageBytes});
#endif
  } else {
    auto tcp = std::make_unique<TcpCommunicator>(int(s->rank_), int(s->WorldSize()), peerOptions,
                                                 std::move(pixelListener));
    tcp->SetPeers(s->registration_.pixels);
    s->peers_ = std::move(tcp);
  }
  const std::string self = "slave " + std::to_string(s->rank_);

  // Children first, then upstream: the tree is wired bottom-up, so when
  // the master's connection is accepted every slave is reachable.
  for (unsigned c : ForwardChildren(s->rank_, s->WorldSize(), config.server.forward)) {
    s->children_.push_back({c, ConnectAs(config, s->table_.at(c), net::Role::Slave, self)});
    // Every link of the tree carries heartbeats both ways: a frozen parent
    // or child is named by its silence, whatever a frame takes.
    s->children_.back().connection->StartHeartbeat(timeout);
  }
  const net::Role upstreamRole = s->rank_ == 0 ? net::Role::Master : net::Role::Slave;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::string missing = self + ": no " + net::RoleName(upstreamRole) + " connected within " +
                              std::to_string(timeout.count()) + " ms";
  while (!s->upstream_) {
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) throw net::NetError(missing);
    std::unique_ptr<net::Connection> c;
    try {
      c = s->listener_->Accept(left);
    } catch (const net::NetError& e) {
      if (std::chrono::steady_clock::now() >= deadline) throw net::NetError(missing);
      // A peer with a bad hello: log it and keep waiting for the right one.
      std::cerr << "aura-slave: " << self << ": " << e.what() << "\n";
      continue;
    }
    if (c->PeerHello().role == upstreamRole) {
      s->upstream_ = std::move(c);
      s->upstream_->SetTimeout(timeout + UpstreamMargin(s->rank_, config.server.forward));
      s->upstream_->StartHeartbeat(timeout);
    } else
      std::cerr << "aura-slave: " << self << ": refused " << c->Describe() << ": expected the "
                << net::RoleName(upstreamRole) << "\n";
  }
  return s;
}

const net::Message& ClusterSession::ReceiveFromUpstream() {
  if (!peeked_) current_ = upstream_->Receive();
  peeked_ = false;
  return current_;
}

const net::Message& ClusterSession::PeekUpstream() {
  if (!peeked_) current_ = upstream_->Receive();
  peeked_ = true;
  return current_;
}

void ClusterSession::ForwardCurrent() {
  for (Child& c : children_) {
    try {
      c.connection->Send(current_);
    } catch (const net::NetError& e) {
      throw net::NetError("slave " + std::to_string(c.rank) + ": " + e.what());
    }
  }
}

void ClusterSession::FinishFrame(std::uint64_t frame) {
  std::vector<ReplicaReport> reports{{std::uint32_t(rank_), replicaHash_}};
  for (Child& c : children_) {
    try {
      const net::Message m = c.connection->Receive();
      if (m.type != net::MessageType::FrameDone || m.frame != frame)
        throw net::NetError("expected FrameDone of frame " + std::to_string(frame) + ", got " +
                            net::TypeName(m.type) + " of frame " + std::to_string(m.frame));
      const auto sub = UnpackFrameDone(m);
      reports.insert(reports.end(), sub.begin(), sub.end());
    } catch (const std::exception& e) {
      throw net::NetError("slave " + std::to_string(c.rank) + " failed in frame " + std::to_string(frame) + ": " +
                          e.what());
    }
  }
  upstream_->Send(PackFrameDone(reports, frame));
}

void ClusterSession::SayGoodbye() {
  for (Child& c : children_) c.connection->Close();  // Close sends the Bye
  if (upstream_) upstream_->Close();
}

void ClusterSession::ReportError(const std::string& what) {
  // A child that failed first has sent its reason already: pass it on, as
  // it may name the peer that began the failure (a frozen one, say), where
  // `what` names only the child that then closed.
  std::string text = what;
  for (Child& c : children_) {
    try {
      c.connection->Poll(std::chrono::milliseconds(0));
    } catch (const net::NetError& e) {
      text += "; " + std::string(e.what());
    }
  }
  if (text.size() > net::kMaxTextLength) text.resize(net::kMaxTextLength);
  for (net::Connection* c : {upstream_.get(), display_.get()}) {
    if (!c || !c->IsOpen()) continue;
    try {
      c->Send(net::PackText(net::MessageType::Error, text));
    } catch (const net::NetError&) {
      // That peer is gone too; it will see the closed connection.
    }
  }
}

net::Connection& ClusterSession::Display(const Config& config, const Endpoint& display) {
  if (!display_) display_ = ConnectAs(config, display, net::Role::Slave, "slave " + std::to_string(rank_));
  return *display_;
}

std::uint64_t ClusterSession::BytesSent() const {
  std::uint64_t n = upstream_ ? upstream_->BytesSent() : 0;
  for (const Child& c : children_) n += c.connection->BytesSent();
  return n;
}

void ClusterSession::SetMonitor(PerformanceMonitor* monitor) {
  if (upstream_) upstream_->SetMonitor(monitor);
  for (const Child& c : children_) c.connection->SetMonitor(monitor);
  if (peers_) peers_->SetMonitor(monitor);
}

std::uint64_t ClusterSession::BytesReceived() const {
  std::uint64_t n = upstream_ ? upstream_->BytesReceived() : 0;
  for (const Child& c : children_) n += c.connection->BytesReceived();
  return n;
}

}  // namespace aura
