#include "core/net/Server.h"

#include "core/net/ServerSession.h"

namespace aura::net {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Ms = std::chrono::milliseconds;

}  // namespace

void Server::Impl::startAccept() {
  // Handlers hold a raw pointer: the Server owns the Impl and outlives every
  // handler that runs (~Server drops the others uninvoked).
  acceptor.async_accept([self = this](const boost::system::error_code& ec, tcp::socket socket) {
    try {
      if (ec == asio::error::operation_aborted || self->stopping) return;
      if (ec) {
        // Out of descriptors or the like: try again shortly instead of spinning.
        self->log("accept failed: " + ec.message());
        self->acceptRetry.expires_after(Ms(100));
        self->acceptRetry.async_wait([self](const boost::system::error_code& e) {
          if (!e && !self->stopping) self->startAccept();
        });
        return;
      }
      if (self->options.maxSessions > 0 && self->sessions.size() >= self->options.maxSessions) {
        self->refuseOverCap(std::move(socket));
      } else {
        const std::uint64_t id = self->nextId++;
        auto session = std::make_shared<SessionImpl>(*self, std::move(socket), id);
        self->sessions.emplace(id, session);
        session->start();
      }
    } catch (const std::exception& e) {
      self->log(std::string("accept failed: ") + e.what());
    } catch (...) {
      self->log("accept failed");
    }
    if (!self->stopping) self->startAccept();
  });
}

void Server::Impl::refuseOverCap(tcp::socket socket) {
  boost::system::error_code ec;
  const auto remote = socket.remote_endpoint(ec);
  const std::string peer = ec ? std::string("unknown peer") : remote.address().to_string() + ":" + std::to_string(remote.port());
  const std::string reason = std::to_string(sessions.size()) + " connections open, the limit (Server.maxConnections)";
  // One small write into an empty send buffer does not block; best effort.
  // A TLS peer would read plain bytes as a broken handshake: it is only
  // closed (a handshake per refused peer would make a flood costly).
  if (!options.tls) {
    const Message refuse = PackText(MessageType::Refuse, reason);
    const auto header = EncodeHeader(refuse);
    socket.non_blocking(true, ec);
    const std::array<asio::const_buffer, 2> bufs{asio::buffer(header), asio::buffer(refuse.payload)};
    socket.write_some(bufs, ec);
  }
  socket.shutdown(tcp::socket::shutdown_both, ec);
  socket.close(ec);
  // A flood must not flood the log: one line a second, with the count since.
  const auto now = std::chrono::steady_clock::now();
  ++capRefusalsUnlogged;
  if (now - lastCapLog < std::chrono::seconds(1)) return;
  const std::uint64_t others = capRefusalsUnlogged - 1;
  log("refused " + peer + ": " + reason +
      (others ? " (and " + std::to_string(others) + " more since the last such line)" : ""));
  lastCapLog = now;
  capRefusalsUnlogged = 0;
}

void Server::Impl::stopNow(bool callHandlers) {
  stopping = true;
  boost::system::error_code ignored;
  acceptor.close(ignored);
  acceptRetry.cancel();
  if (signals) signals->cancel(ignored);
  auto all = sessions;  // closeNow erases from `sessions`
  for (auto& [id, session] : all) session->closeNow("server stopping", callHandlers);
  sessions.clear();
}

Server::Server(ServerOptions options, ServerHandlers handlers)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(handlers))) {
  const ServerOptions& o = impl_->options;
  impl_->address = OpenAcceptor(impl_->acceptor, o.address, o.port);
  impl_->startAccept();
}

Server::~Server() {
  impl_->stopNow(false);
  impl_->io.stop();
}

std::uint16_t Server::Port() const {
  boost::system::error_code ec;
  return impl_->acceptor.local_endpoint(ec).port();
}

std::string Server::Address() const { return impl_->address; }

void Server::Run() {
  impl_->io.restart();
  impl_->io.run();
}

void Server::Stop() {
  asio::post(impl_->io, [impl = impl_.get()] { impl->stopNow(true); });
}

void Server::StopOnSignals(const std::vector<int>& signals, std::function<void(int)> onSignal) {
  auto& set = impl_->signals.emplace(impl_->io);
  for (int s : signals) set.add(s);
  set.async_wait([impl = impl_.get(), onSignal = std::move(onSignal)](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    try {
      if (onSignal) onSignal(signal);
    } catch (...) {
      impl->log("signal handler failed");
    }
    impl->stopNow(true);
  });
}

void Server::Post(std::function<void()> task) {
  asio::post(impl_->io, [impl = impl_.get(), task = std::move(task)] {
    try {
      task();
    } catch (const std::exception& e) {
      impl->log(std::string("posted task failed: ") + e.what());
    } catch (...) {
      impl->log("posted task failed");
    }
  });
}

void Server::Log(const std::string& line) const { impl_->log(line); }

}  // namespace aura::net
