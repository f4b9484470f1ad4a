#include "core/cluster/ArsService.h"

#include <algorithm>
#include <csignal>
#include <map>
#include <vector>

#include "aura/Config.h"
#include "aura/Error.h"
#include "core/cluster/Advertise.h"
#include "core/cluster/ConnectAs.h"
#include "core/net/Server.h"

namespace aura {
namespace {

// ARS messages are a few hundred bytes; a tighter limit than
// Server.maxMessageBytes rejects a bogus length before anything is buffered.
constexpr std::size_t kArsMaxPayload = 1u << 20;

net::ServerOptions serverOptions(const Config& config, std::optional<std::uint16_t> port) {
  net::ServerOptions o;
  o.address = config.server.bind;
  o.port = port ? *port : config.server.ars.port;
  o.self = HelloAs(config, net::Role::Ars, "aura-ars");
  o.accepts = {net::Role::Slave, net::Role::Master, net::Role::Display};
  o.timeout = std::chrono::milliseconds(config.server.timeoutMs);
  // Slaves send Register and masters QueryAccessPoint right after the hello:
  // an authenticated peer that says nothing more is dropped.
  o.firstMessageTimeout = o.timeout;
  o.maxPayload = std::min<std::size_t>(config.server.maxMessageBytes, kArsMaxPayload);
  o.maxSessions = config.server.maxConnections;
  o.tls = TlsOf(config);
  o.logPrefix = "aura-ars: ";
  return o;
}

}  // namespace

struct ArsService::Impl {
  Impl(const Config& config, unsigned expect, std::optional<std::uint16_t> port)
      : server(serverOptions(config, port),
               net::ServerHandlers{
                   nullptr,
                   [this](const net::SessionPtr& s, net::Message m) { onMessage(s, std::move(m)); },
                   [this](const net::SessionPtr& s, const std::string& reason) { onClosed(s, reason); },
               }),
        ranks(expect) {}

  struct Slave {
    Endpoint endpoint;
    std::uint16_t pixelPort = 0;
    net::SessionPtr session;
  };

  void onMessage(const net::SessionPtr& session, net::Message m) {
    switch (m.type) {
      case net::MessageType::Register:
        return onRegister(session, m);
      case net::MessageType::QueryAccessPoint:
        return onQuery(session);
      default:
        session->Refuse("unexpected " + net::TypeName(m.type) +
                        " message (the ARS takes Register and QueryAccessPoint)");
    }
  }

  void refuse(const net::SessionPtr& session, const std::string& what, const std::string& reason) {
    server.Log("refused " + what + " from " + session->Describe() + ": " + reason);
    session->Refuse(reason);
  }

  void onRegister(const net::SessionPtr& session, const net::Message& m) {
    if (session->PeerHello().role != net::Role::Slave)
      return refuse(session, "Register", "only slaves register (this connection is a " +
                                             net::RoleName(session->PeerHello().role) + ")");
    net::Register r;
    try {
      r = net::Unpack<net::Register>(m);
    } catch (const DecodeError& e) {
      return refuse(session, "Register", std::string("malformed ") + e.what());
    }
    if (const auto it = rankOf.find(session->Id()); it != rankOf.end())
      return refuse(session, "Register", "this connection is already registered as rank " + std::to_string(it->second));
    if (IsWildcardAddress(r.host))
      return refuse(session, "Register of " + Endpoint{r.host, r.port}.ToString(),
                    "advertised address " + r.host +
                        " is a wildcard, which no peer can connect to (set Server.advertise to an address the "
                        "peers reach, or leave it empty for the address this registration comes from)");
    // No host: the slave bound a wildcard or loopback address, and the
    // address it reached us from is the one its peers can reach it at.
    const Endpoint endpoint{r.host.empty() ? PeerAddress(session->Peer()) : r.host, r.port};
    const std::string what = "Register of " + endpoint.ToString();
    if (registered == ranks.size())
      return refuse(session, what, "session full: " + std::to_string(registered) + " of " +
                                       std::to_string(ranks.size()) + " slaves registered");
    for (std::size_t i = 0; i < ranks.size(); ++i)
      if (ranks[i] && ranks[i]->endpoint == endpoint)
        return refuse(session, what, endpoint.ToString() + " is already registered as rank " + std::to_string(i));
    std::size_t rank = 0;
    if (r.rankHint >= 0) {
      rank = std::size_t(r.rankHint);
      if (rank >= ranks.size())
        return refuse(session, what, "rank hint " + std::to_string(rank) + " is out of range [0, " +
                                         std::to_string(ranks.size() - 1) + "]");
      if (ranks[rank])
        return refuse(session, what, "rank " + std::to_string(rank) + " is already taken by " +
                                         ranks[rank]->endpoint.ToString());
    } else {
      while (ranks[rank]) ++rank;  // a free rank exists: the session is not full
    }
    ranks[rank] = Slave{endpoint, r.pixelPort, session};
    rankOf[session->Id()] = unsigned(rank);
    ++registered;
    server.Log("slave " + std::to_string(rank) + " registered: " + endpoint.ToString() + " (" +
               std::to_string(registered) + " of " + std::to_string(ranks.size()) + ")");
    session->Send(net::Pack(net::Registered{std::uint32_t(rank), std::uint32_t(ranks.size())}));
    if (registered == ranks.size()) complete();
  }

  void complete() {
    complete_ = true;
    net::SessionTable table;
    for (const auto& s : ranks) {
      table.slaves.push_back(s->endpoint);
      table.pixelPorts.push_back(s->pixelPort);
    }
    const net::Message message = net::Pack(table);
    for (const auto& s : ranks) s->session->Send(message);
    server.Log("session complete: " + std::to_string(ranks.size()) + " slaves, access point " +
               ranks[0]->endpoint.ToString());
    for (const auto& master : waiting) answer(master);
    waiting.clear();
  }

  void answer(const net::SessionPtr& session) {
    session->Send(net::Pack(net::AccessPoint{ranks[0]->endpoint, std::uint32_t(ranks.size())}));
  }

  void onQuery(const net::SessionPtr& session) {
    if (complete_) return answer(session);
    server.Log(session->Describe() + " waits for the session (" + std::to_string(registered) + " of " +
               std::to_string(ranks.size()) + " slaves registered)");
    waiting.push_back(session);
  }

  void onClosed(const net::SessionPtr& session, const std::string& reason) {
    std::erase(waiting, session);
    const auto it = rankOf.find(session->Id());
    if (it == rankOf.end()) return;
    const unsigned rank = it->second;
    rankOf.erase(it);
    if (reason == "server stopping") return;
    const std::string who = "slave " + std::to_string(rank) + " (" + ranks[rank]->endpoint.ToString() + ")";
    if (complete_) {
      // The table has gone out: the rank stays, so the others keep a consistent view.
      ranks[rank]->session.reset();
      server.Log(who + " disconnected");
      return;
    }
    ranks[rank].reset();
    --registered;
    server.Log(who + " disconnected; rank " + std::to_string(rank) + " is free again");
  }

  net::Server server;  // first: destroyed last, after the sessions held below
  std::vector<std::optional<Slave>> ranks;
  std::map<std::uint64_t, unsigned> rankOf;  // session id -> rank
  std::vector<net::SessionPtr> waiting;      // masters waiting for completion
  std::size_t registered = 0;
  bool complete_ = false;
};

ArsService::ArsService(const Config& config, unsigned expect, std::optional<std::uint16_t> port) {
  AURA_ASSERT(expect > 0, "aura::ArsService::ArsService(): a session needs at least one slave");
  impl_ = std::make_unique<Impl>(config, expect, port);
}

ArsService::~ArsService() = default;

std::uint16_t ArsService::Port() const { return impl_->server.Port(); }
std::string ArsService::Address() const { return impl_->server.Address(); }

void ArsService::StopOnSignals() {
  impl_->server.StopOnSignals({SIGINT, SIGTERM}, [this](int signal) {
    impl_->server.Log(std::string("stopping (") + (signal == SIGINT ? "SIGINT" : "SIGTERM") + ")");
  });
}

void ArsService::Run() { impl_->server.Run(); }
void ArsService::Stop() { impl_->server.Stop(); }

}  // namespace aura
