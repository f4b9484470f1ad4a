// Boost.Asio for the message layer's .cpp files only (never include it from
// a header others include): the include order Boost 1.74 needs, and the one
// way we open a listening socket.
#pragma once

#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it

#include <boost/asio.hpp>

#include <cstdint>
#include <string>

#include "core/net/Message.h"

namespace aura::net {

// Opens, binds and listens on address:port (0: an ephemeral port); returns
// "address:actual-port". NetError "listen on ADDRESS:PORT: <reason>".
inline std::string OpenAcceptor(boost::asio::ip::tcp::acceptor& acceptor, const std::string& address,
                                std::uint16_t port) {
  using boost::asio::ip::tcp;
  const std::string where = "listen on " + address + ":" + std::to_string(port) + ": ";
  boost::system::error_code ec;
  const auto ip = boost::asio::ip::make_address(address, ec);
  if (ec) throw NetError(where + "not an IP address");
  const tcp::endpoint endpoint(ip, port);
  acceptor.open(endpoint.protocol(), ec);
  if (!ec) acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(boost::asio::socket_base::max_listen_connections, ec);
  if (ec) throw NetError(where + ec.message());
  return address + ":" + std::to_string(acceptor.local_endpoint().port());
}

}  // namespace aura::net
