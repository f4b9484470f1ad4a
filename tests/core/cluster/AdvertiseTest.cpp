// Which address a slave advertises, and how the ARS reads a peer's address.
#include <gtest/gtest.h>

#include "aura/Config.h"
#include "core/cluster/Advertise.h"

namespace aura {
namespace {

Config withServer(const std::string& bind, const std::string& advertise) {
  Config c;
  c.server.bind = bind;
  c.server.advertise = advertise;
  return c;
}

TEST(Advertise, aWildcardOrLoopbackBindLeavesTheHostToTheArs) {
  struct Case {
    const char* bind;
    const char* advertise;
    const char* sent;
  };
  for (const Case c : {Case{"127.0.0.1", "", ""}, Case{"0.0.0.0", "", ""}, Case{"::", "", ""},
                       Case{"localhost", "", ""}, Case{"::1", "", ""}, Case{"10.0.0.7", "", "10.0.0.7"},
                       Case{"node7", "", "node7"}, Case{"0.0.0.0", "203.0.113.5", "203.0.113.5"},
                       Case{"10.0.0.7", "gateway.example", "gateway.example"}})
    EXPECT_EQ(AdvertisedHost(withServer(c.bind, c.advertise)), c.sent) << c.bind << " / " << c.advertise;
}

TEST(Advertise, wildcardAndLoopbackAddressesAreRecognised) {
  for (const char* h : {"0.0.0.0", "::", "[::]", "0:0::0"}) EXPECT_TRUE(IsWildcardAddress(h)) << h;
  for (const char* h : {"", "127.0.0.1", "10.0.0.1", "node", "0.0.0.1", "::1"}) EXPECT_FALSE(IsWildcardAddress(h)) << h;
  for (const char* h : {"localhost", "127.0.0.1", "127.1.2.3", "::1", "[::1]"}) EXPECT_TRUE(IsLoopbackAddress(h)) << h;
  for (const char* h : {"", "0.0.0.0", "10.0.0.1", "128.0.0.1", "node", "::"}) EXPECT_FALSE(IsLoopbackAddress(h)) << h;
}

TEST(Advertise, thePeerAddressDropsThePortAndTheIpv6MappingOfIpv4) {
  EXPECT_EQ(PeerAddress("10.0.0.7:45012"), "10.0.0.7");
  EXPECT_EQ(PeerAddress("::ffff:10.0.0.7:45012"), "10.0.0.7");
  EXPECT_EQ(PeerAddress("fe80::1:45012"), "fe80::1");
  EXPECT_EQ(PeerAddress("::1:45012"), "::1");
}

}  // namespace
}  // namespace aura
