#include "core/net/TcpInfo.h"

#if defined(__linux__)
#include <linux/tcp.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstddef>
#endif

namespace aura::net {

std::optional<double> TcpDeliveryRate(int fd) {
#if defined(__linux__)
  tcp_info info{};
  socklen_t size = sizeof info;
  // An older kernel fills a shorter struct and says so in `size`.
  if (getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &size) != 0 ||
      size < offsetof(tcp_info, tcpi_delivery_rate) + sizeof info.tcpi_delivery_rate || info.tcpi_delivery_rate == 0)
    return std::nullopt;
  return double(info.tcpi_delivery_rate);
#else
  (void)fd;
  return std::nullopt;
#endif
}

}  // namespace aura::net
