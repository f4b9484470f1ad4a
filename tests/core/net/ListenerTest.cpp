// Listener hellos run side by side: a silent connection does not hold back
// the peers after it (it once made a slave miss its master during wiring).
#include <gtest/gtest.h>

#include <future>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it

#include <boost/asio.hpp>

#include "core/net/Connection.h"
#include "support/TestSupport.h"

namespace aura::net {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Ms = std::chrono::milliseconds;

const Hello kSlave{kProtocolVersion, Role::Slave, "t0ken", "slave 0"};
const Hello kMaster{kProtocolVersion, Role::Master, "t0ken", "master"};

// A TCP connection that never sends a byte.
struct SilentPeer {
  asio::io_context io;
  tcp::socket socket{io};
  explicit SilentPeer(std::uint16_t port) { socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port)); }
  std::uint16_t Port() const { return socket.local_endpoint().port(); }
};

TEST(Listener, silentPeersDoNotDelayTheNextPeersHello) {
  // Each silent peer has 1 s for its hello; the master must not wait for them.
  Listener listener("127.0.0.1", 0, kSlave, {Role::Master}, Ms(1000), 1 << 20);
  SilentPeer first(listener.Port()), second(listener.Port());
  auto client = std::async(std::launch::async, [&] {
    return Connection::Connect("127.0.0.1", listener.Port(), kMaster, Ms(5000), 1 << 20);
  });
  const auto accepted = listener.Accept(Ms(5000));
  EXPECT_EQ(accepted->PeerHello().name, "master");
  EXPECT_EQ(client.get()->PeerHello().name, "slave 0");
  // The silent ones are refused at their own deadline, one per Accept().
  for (const SilentPeer* p : {&first, &second})
    EXPECT_EQ(test::NetErrorOf([&] { listener.Accept(Ms(5000)); }),
              "refused 127.0.0.1:" + std::to_string(p->Port()) + ": no Hello within 1000 ms");
}

}  // namespace
}  // namespace aura::net
