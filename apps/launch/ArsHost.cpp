#include "launch/ArsHost.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <memory>

#include "launch/LaunchError.h"

namespace aura {
namespace {

constexpr const char* kHint =
    "; the remote slaves reach the ARS and the display there (give --ars-host this machine's address on the "
    "slaves' network)";

std::string numeric(const sockaddr* address, socklen_t length) {
  char text[NI_MAXHOST] = {};
  ::getnameinfo(address, length, text, sizeof text, nullptr, 0, NI_NUMERICHOST);
  return text;
}

bool isLoopback(const sockaddr* address) {
  if (address->sa_family == AF_INET)
    return (ntohl(reinterpret_cast<const sockaddr_in*>(address)->sin_addr.s_addr) >> 24) == 127;
  const auto* v6 = reinterpret_cast<const sockaddr_in6*>(address);
  return IN6_IS_ADDR_LOOPBACK(&v6->sin6_addr) ||
         (IN6_IS_ADDR_V4MAPPED(&v6->sin6_addr) && v6->sin6_addr.s6_addr[12] == 127);
}

// Only an address of this machine can be bound (port 0: nothing is taken).
bool isOwnAddress(const addrinfo& a) {
  const int fd = ::socket(a.ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  const bool bound = ::bind(fd, a.ai_addr, a.ai_addrlen) == 0;
  ::close(fd);
  return bound;
}

}  // namespace

void CheckArsHost(const std::string& name) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(name.c_str(), nullptr, &hints, &found); rc != 0)
    throw LaunchError("--ars-host " + name + ": cannot resolve it (" + ::gai_strerror(rc) + ")");
  const std::unique_ptr<addrinfo, decltype(&::freeaddrinfo)> guard(found, ::freeaddrinfo);
  bool loopback = true;
  for (const addrinfo* a = found; a; a = a->ai_next) {
    if (isLoopback(a->ai_addr)) continue;
    loopback = false;
    if (isOwnAddress(*a)) return;
  }
  const std::string address = numeric(found->ai_addr, found->ai_addrlen);
  const std::string named = address == name ? "--ars-host " + name : "--ars-host " + name + " (" + address + ")";
  if (loopback) throw LaunchError(named + " is a loopback address" + kHint);
  throw LaunchError(named + " is not an address of this machine" + kHint);
}

}  // namespace aura
