#include "core/compositing/TcpCommunicator.h"

#include <atomic>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "aura/Error.h"
#include "core/compositing/Mailbox.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {

// A Pixels message is the data followed by an 8-byte trailer: u32 source rank,
// u32 tag (a trailer, not a header, so neither side moves the pixels). The
// frame is the message header's. Each connection starts with one Pixels
// message whose tag is kIdentifyTag and whose data is empty: it names the
// connecting rank before the accepting side starts reading for it.

namespace {

using Ms = std::chrono::milliseconds;

constexpr std::uint32_t kIdentifyTag = 0xFFFFFFFFu;
constexpr std::size_t kTrailer = 8;
constexpr Ms kPollInterval{20};  // how soon the service threads notice a shutdown

void appendTrailer(std::vector<std::byte>& bytes, int source, std::uint32_t tag) {
  const auto n = bytes.size();
  const auto rank = std::uint32_t(source);
  bytes.resize(n + kTrailer);
  std::memcpy(bytes.data() + n, &rank, 4);
  std::memcpy(bytes.data() + n + 4, &tag, 4);
}

// Splits off the trailer; false if there is none.
bool takeTrailer(std::vector<std::byte>& bytes, std::uint32_t& source, std::uint32_t& tag) {
  if (bytes.size() < kTrailer) return false;
  const auto n = bytes.size() - kTrailer;
  std::memcpy(&source, bytes.data() + n, 4);
  std::memcpy(&tag, bytes.data() + n + 4, 4);
  bytes.resize(n);
  return true;
}

}  // namespace

struct TcpCommunicator::Impl {
  Impl(int rank, int size, Options o, std::unique_ptr<net::Listener> bound)
      : rank(rank),
        size(size),
        options(std::move(o)),
        hello{net::kProtocolVersion, net::Role::Slave, options.token, "compositing " + RankText(rank)},
        listener(bound ? std::move(bound) : ListenForPeers(options)),
        out(std::size_t(size)) {}

  int rank;
  int size;
  Options options;
  net::Hello hello;
  Mailbox mailbox;
  std::unique_ptr<net::Listener> listener;
  std::vector<Endpoint> peers;
  std::vector<std::unique_ptr<net::Connection>> out;  // by rank, connected on the first send
  std::atomic<bool> stop{false};
  // The reader threads count into it under the mutex, so that once
  // SetMonitor(nullptr) returns no thread touches the old monitor.
  std::mutex monitorMutex;
  PerformanceMonitor* monitor = nullptr;
  std::thread acceptor;
  std::vector<std::thread> readers;  // touched by the acceptor thread only, until it is joined

  void acceptLoop() {
    while (!stop) {
      std::unique_ptr<net::Connection> c;
      int source = -1;
      try {
        c = listener->Accept(kPollInterval);
        net::Message m = c->Receive();
        std::uint32_t from = 0, tag = 0;
        if (m.type != net::MessageType::Pixels || !takeTrailer(m.payload, from, tag) || tag != kIdentifyTag ||
            !m.payload.empty() || from >= std::uint32_t(size) || int(from) == rank)
          continue;  // not one of our ranks: drop the connection
        source = int(from);
      } catch (const net::NetError&) {
        continue;  // a time-out, a refused or a broken peer: keep accepting
      }
      mailbox.ClearFailure(source);
      readers.emplace_back([this, source, conn = std::shared_ptr<net::Connection>(std::move(c))] {
        readLoop(*conn, source);
      });
    }
  }

  void readLoop(net::Connection& c, int source) {
    const std::string from = RankText(source);
    while (!stop) {
      std::optional<net::Message> m;
      try {
        m = c.Poll(kPollInterval);
      } catch (const net::NetError& e) {
        if (!stop) mailbox.Fail(source, e.what());
        return;
      }
      if (!m) continue;
      // By message, not by read: the read that took the identification
      // may have taken the first pixels too. Before the mailbox has it.
      countReceived(net::kHeaderSize + m->payload.size());
      if (m->type == net::MessageType::Bye) {
        mailbox.Fail(source, from + " closed the connection");
        return;
      }
      std::uint32_t sender = 0, tag = 0;
      if (m->type != net::MessageType::Pixels || !takeTrailer(m->payload, sender, tag) ||
          sender != std::uint32_t(source)) {
        mailbox.Fail(source, c.Describe() + ": unexpected " + net::TypeName(m->type) + " message on the link from " +
                                 from);
        c.Close();
        return;
      }
      mailbox.Put(source, tag, m->frame, std::move(m->payload));
    }
  }

  void countReceived(std::uint64_t bytes) {
    std::lock_guard lock(monitorMutex);
    if (monitor) monitor->AddBytesReceived(bytes);
  }

  net::Connection& connection(int to, const std::string& who) {
    auto& c = out[std::size_t(to)];
    if (c && c->IsOpen()) return *c;
    AURA_ASSERT(!peers.empty(), "aura::TcpCommunicator::Send(): SetPeers() was not called");
    const Endpoint& e = peers[std::size_t(to)];
    try {
      c = net::Connection::Connect(e.host, e.port, hello, options.timeout, net::kMaxHandshakeBytes, options.tls);
      std::vector<std::byte> identify;
      appendTrailer(identify, rank, kIdentifyTag);
      c->Send(net::Message{net::MessageType::Pixels, 0, std::move(identify)});
      // Counted from here, as the reader on the other side counts: the
      // handshake and the identification are no one's frame traffic.
      c->SetMonitor(monitor);
    } catch (const net::NetError& err) {
      c.reset();
      throw net::NetError(who + ": send to " + RankText(to) + ": " + err.what());
    }
    return *c;
  }

  ~Impl() {
    stop = true;
    for (auto& c : out)
      if (c) c->Close();
    if (acceptor.joinable()) acceptor.join();
    for (auto& t : readers) t.join();
  }
};

std::unique_ptr<net::Listener> TcpCommunicator::ListenForPeers(const Options& options) {
  const net::Hello self{net::kProtocolVersion, net::Role::Slave, options.token, "compositing"};
  return std::make_unique<net::Listener>(options.listenAddress, options.port, self,
                                         std::vector<net::Role>{net::Role::Slave}, options.timeout,
                                         options.maxMessageBytes, options.tls);
}

TcpCommunicator::TcpCommunicator(int rank, int size, Options options, std::unique_ptr<net::Listener> bound)
    : Communicator(rank, size, options.timeout),
      impl_(std::make_unique<Impl>(rank, size, std::move(options), std::move(bound))) {
  impl_->acceptor = std::thread([impl = impl_.get()] { impl->acceptLoop(); });
}

TcpCommunicator::~TcpCommunicator() = default;

std::uint16_t TcpCommunicator::Port() const { return impl_->listener->Port(); }

void TcpCommunicator::SetPeers(std::vector<Endpoint> peers) {
  AURA_ASSERT(int(peers.size()) == Size(), "aura::TcpCommunicator::SetPeers(): " + std::to_string(peers.size()) +
                                               " endpoints for a world of " + std::to_string(Size()));
  impl_->peers = std::move(peers);
}

void TcpCommunicator::doSend(int rank, std::uint32_t tag, std::vector<std::byte> bytes) {
  net::Connection& c = impl_->connection(rank, Who());
  appendTrailer(bytes, Rank(), tag);
  try {
    c.Send(net::Message{net::MessageType::Pixels, Frame(), std::move(bytes)});
  } catch (const net::NetError& e) {
    impl_->out[std::size_t(rank)].reset();  // reconnect on the next send
    throw net::NetError(Who() + ": send to " + RankText(rank) + ": " + e.what());
  }
}

bool TcpCommunicator::doReceive(int rank, std::uint32_t tag, std::chrono::milliseconds timeout,
                                std::vector<std::byte>& out) {
  return impl_->mailbox.Take(rank, tag, Frame(), timeout, out, Who());
}

void TcpCommunicator::doSetFrame(std::uint64_t frame) { impl_->mailbox.Purge(frame); }

std::optional<double> TcpCommunicator::doLinkRate(int rank) const {
  if (rank < 0 || rank >= Size()) return std::nullopt;
  const auto& c = impl_->out[std::size_t(rank)];
  return c ? c->DeliveryRate() : std::nullopt;
}

void TcpCommunicator::doSetMonitor(PerformanceMonitor* monitor) {
  {
    std::lock_guard lock(impl_->monitorMutex);
    impl_->monitor = monitor;
  }
  for (auto& c : impl_->out)
    if (c) c->SetMonitor(monitor);
}

}  // namespace aura
