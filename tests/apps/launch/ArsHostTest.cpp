// aura-launch's check of --ars-host: it must name this machine as the remote
// slaves reach it, not loopback, not another machine, not nothing.
#include "launch/ArsHost.h"

#include <gtest/gtest.h>

#include <ifaddrs.h>
#include <netdb.h>
#include <netinet/in.h>

#include "launch/LaunchError.h"

namespace aura {
namespace {

const std::string kHint =
    "; the remote slaves reach the ARS and the display there (give --ars-host this machine's address on the "
    "slaves' network)";

std::string errorOf(const std::string& name) {
  try {
    CheckArsHost(name);
  } catch (const LaunchError& e) {
    return e.what();
  }
  return "no error";
}

// A non-loopback IPv4 address of this machine, or "".
std::string ownAddress() {
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return "";
  std::string found;
  for (const ifaddrs* i = list; i && found.empty(); i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    char text[NI_MAXHOST];
    if (::getnameinfo(i->ifa_addr, sizeof(sockaddr_in), text, sizeof text, nullptr, 0, NI_NUMERICHOST) == 0 &&
        std::string(text).rfind("127.", 0) != 0)
      found = text;
  }
  ::freeifaddrs(list);
  return found;
}

TEST(LaunchArsHost, aNameThatDoesNotResolveIsAnError) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo("nosuch.invalid", nullptr, &hints, &found);
  ASSERT_NE(rc, 0) << "nosuch.invalid resolves here";
  EXPECT_EQ(errorOf("nosuch.invalid"), std::string("--ars-host nosuch.invalid: cannot resolve it (") +
                                           ::gai_strerror(rc) + ")");
}

TEST(LaunchArsHost, loopbackAndOtherMachinesAreRefused) {
  EXPECT_EQ(errorOf("127.0.0.1"), "--ars-host 127.0.0.1 is a loopback address" + kHint);
  const std::string localhost = errorOf("localhost");
  EXPECT_EQ(localhost.rfind("--ars-host localhost (", 0), 0u) << localhost;
  EXPECT_TRUE(localhost.ends_with(") is a loopback address" + kHint)) << localhost;
  // TEST-NET-2 (RFC 5737): routable in form, never an address of this machine.
  EXPECT_EQ(errorOf("198.51.100.7"), "--ars-host 198.51.100.7 is not an address of this machine" + kHint);
}

TEST(LaunchArsHost, anAddressOfThisMachineIsAccepted) {
  const std::string own = ownAddress();
  if (own.empty()) GTEST_SKIP() << "this machine has no IPv4 address but loopback";
  EXPECT_EQ(errorOf(own), "no error");
}

}  // namespace
}  // namespace aura
