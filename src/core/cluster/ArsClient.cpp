#include "core/cluster/ArsClient.h"

#include "aura/Config.h"
#include "core/cluster/ConnectAs.h"

namespace aura {
namespace {

using Ms = std::chrono::milliseconds;

// The next message, which must be of `type` (a Refuse or Error throws in Receive).
template <class T>
T expect(net::Connection& c, std::optional<net::Message> m, const std::string& waitingFor) {
  if (!m) throw net::NetError(c.Describe() + ": no " + net::TypeName(T::kType) + " within " + waitingFor);
  try {
    return net::Unpack<T>(*m);
  } catch (const DecodeError& e) {
    c.Close();
    throw net::NetError(c.Describe() + ": bad answer: " + e.what());
  }
}

std::string ms(Ms t) { return std::to_string(t.count()) + " ms"; }

}  // namespace

ArsRegistration ArsClient::Register(const Config& config, const std::string& host, std::uint16_t port, int rankHint,
                                    std::optional<Ms> wait, std::uint16_t pixelPort) {
  auto c = ConnectAs(config, config.server.ars, net::Role::Slave, "slave " + (host.empty() ? "port " + std::to_string(port)
                                                                           : Endpoint{host, port}.ToString()));
  c->Send(net::Pack(net::Register{host, port, rankHint, pixelPort}));
  const auto registered = expect<net::Registered>(*c, c->Receive(), ms(c->Timeout()));

  const Ms limit = wait.value_or(Ms(config.server.timeoutMs));
  const auto table = expect<net::SessionTable>(
      *c, c->Poll(limit),
      ms(limit) + " (registered as rank " + std::to_string(registered.rank) + " of " +
          std::to_string(registered.worldSize) + "; not every slave has registered)");
  const auto mismatch = [&](const Endpoint& e) { return e.port != port || (!host.empty() && e.host != host); };
  if (table.slaves.size() != registered.worldSize || mismatch(table.slaves[registered.rank]))
    throw net::NetError(c->Describe() + ": the SessionTable does not match the registration as rank " +
                        std::to_string(registered.rank) + " of " + std::to_string(registered.worldSize));
  std::vector<Endpoint> pixels;
  for (std::size_t i = 0; i < table.slaves.size(); ++i) pixels.push_back({table.slaves[i].host, table.pixelPorts.at(i)});
  return ArsRegistration{registered.rank, registered.worldSize, table.slaves, std::move(pixels), std::move(c)};
}

ArsAccessPoint ArsClient::QueryAccessPoint(const Config& config, std::optional<Ms> wait) {
  auto c = ConnectAs(config, config.server.ars, net::Role::Master, "master");
  c->Send(net::Message{net::MessageType::QueryAccessPoint, 0, {}});
  const Ms limit = wait.value_or(Ms(config.server.timeoutMs));
  const auto ap = expect<net::AccessPoint>(*c, c->Poll(limit), ms(limit) + " (the session is not complete)");
  c->Close();
  return ArsAccessPoint{ap.endpoint, ap.worldSize};
}

}  // namespace aura
