// The kernel's own measure of a TCP connection, apart from Asio: glibc's
// <netinet/tcp.h>, which Asio includes, has no delivery rate, and
// <linux/tcp.h>, which has it, cannot be included beside it.
#pragma once

#include <optional>

namespace aura::net {

// Bytes per second that socket `fd` delivered to its peer in the kernel's
// latest sample (TCP_INFO's tcpi_delivery_rate, Linux 4.9 and later);
// nothing if the kernel gives none or has no sample yet.
std::optional<double> TcpDeliveryRate(int fd);

}  // namespace aura::net
