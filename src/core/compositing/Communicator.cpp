#include "core/compositing/Communicator.h"

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <utility>

#include "aura/Error.h"
#include "core/perf/PerformanceMonitor.h"
#include "core/net/Connection.h"

namespace aura {
namespace {

using Ms = std::chrono::milliseconds;

std::string rankText(int rank) { return "rank " + std::to_string(rank); }

// Messages that arrived for one rank, by (source, tag), each with the frame it
// was sent in. Filled by senders (in process) or reader threads (TCP), taken
// by the rank's own thread.
class Mailbox {
 public:
  void Put(int source, std::uint32_t tag, std::uint64_t frame, std::vector<std::byte> bytes) {
    {
      std::lock_guard lock(mutex_);
      if (frame < floor_) return;  // a straggler of an abandoned frame
      queues_[{source, tag}].push_back(Entry{frame, std::move(bytes)});
    }
    ready_.notify_all();
  }

  // The oldest message of `frame` from `source` with `tag`; false on time-out.
  // Throws NetError (prefixed by `who`) if the link from `source` failed and
  // nothing is queued.
  bool Take(int source, std::uint32_t tag, std::uint64_t frame, Ms timeout, std::vector<std::byte>& out,
            const std::string& who) {
    std::unique_lock lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    const Key key{source, tag};
    for (bool last = false;;) {
      if (const auto it = queues_.find(key); it != queues_.end()) {
        auto& queue = it->second;
        for (auto e = queue.begin(); e != queue.end();) {
          if (e->frame < frame) {
            e = queue.erase(e);
          } else if (e->frame == frame) {
            out = std::move(e->bytes);
            queue.erase(e);
            if (queue.empty()) queues_.erase(it);
            return true;
          } else {
            ++e;
          }
        }
      }
      if (const auto f = failures_.find(source); f != failures_.end())
        throw net::NetError(who + ": receive from " + rankText(source) + " failed: " + f->second);
      if (last) return false;
      // One more look after a time-out: a message may have come with it.
      last = ready_.wait_until(lock, deadline) == std::cv_status::timeout;
    }
  }

  // Drops every message of a frame before `frame`, now and when it arrives.
  void Purge(std::uint64_t frame) {
    std::lock_guard lock(mutex_);
    floor_ = frame;
    for (auto it = queues_.begin(); it != queues_.end();) {
      std::erase_if(it->second, [&](const Entry& e) { return e.frame < frame; });
      it = it->second.empty() ? queues_.erase(it) : std::next(it);
    }
  }

  void Fail(int source, std::string reason) {
    {
      std::lock_guard lock(mutex_);
      failures_[source] = std::move(reason);
    }
    ready_.notify_all();
  }

  void ClearFailure(int source) {
    std::lock_guard lock(mutex_);
    failures_.erase(source);
  }

 private:
  using Key = std::pair<int, std::uint32_t>;
  struct Entry {
    std::uint64_t frame;
    std::vector<std::byte> bytes;
  };
  std::mutex mutex_;
  std::condition_variable ready_;
  std::map<Key, std::deque<Entry>> queues_;
  std::map<int, std::string> failures_;
  std::uint64_t floor_ = 0;
};

}  // namespace

// --- Communicator ----------------------------------------------------------

Communicator::Communicator(int rank, int size, std::chrono::milliseconds timeout)
    : rank_(rank), size_(size), timeout_(timeout) {
  AURA_ASSERT(size >= 1 && rank >= 0 && rank < size,
              "aura::Communicator: rank " + std::to_string(rank) + " in a world of " + std::to_string(size));
}

Communicator::~Communicator() = default;

std::string Communicator::Who() const { return rankText(rank_); }

void Communicator::Send(int rank, std::uint32_t tag, std::vector<std::byte> bytes) {
  AURA_ASSERT(rank >= 0 && rank < size_ && rank != rank_,
              "aura::Communicator::Send(): " + Who() + " cannot send to rank " + std::to_string(rank) +
                  " (world of " + std::to_string(size_) + ")");
  AURA_ASSERT(tag < kMaxTag, "aura::Communicator::Send(): tag " + std::to_string(tag) + " is reserved");
  const std::size_t n = bytes.size();
  const PerfScope scope(monitor_, "send", tag);
  doSend(rank, tag, std::move(bytes));
  bytesSent_ += n;
  ++messagesSent_;
}

std::vector<std::byte> Communicator::Receive(int rank, std::uint32_t tag) {
  AURA_ASSERT(rank >= 0 && rank < size_ && rank != rank_,
              "aura::Communicator::Receive(): " + Who() + " cannot receive from rank " + std::to_string(rank) +
                  " (world of " + std::to_string(size_) + ")");
  std::vector<std::byte> out;
  const PerfScope scope(monitor_, "receive", tag);
  if (!doReceive(rank, tag, timeout_, out))
    throw net::NetError(Who() + ": receive from " + rankText(rank) + " timed out after " +
                        std::to_string(timeout_.count()) + " ms (tag " + std::to_string(tag) + ")");
  bytesReceived_ += out.size();
  ++messagesReceived_;
  return out;
}

void Communicator::SetFrame(std::uint64_t frame) {
  frame_ = frame;
  doSetFrame(frame);
}

void Communicator::SetMonitor(PerformanceMonitor* monitor) {
  monitor_ = monitor;
  doSetMonitor(monitor);
}

void Communicator::ResetCounters() { bytesSent_ = bytesReceived_ = messagesSent_ = messagesReceived_ = 0; }

// --- in process --------------------------------------------------------------

struct InProcessGroup::Shared {
  std::vector<std::unique_ptr<Mailbox>> boxes;
};

namespace {

class InProcessCommunicator final : public Communicator {
 public:
  InProcessCommunicator(int rank, int size, Ms timeout, std::vector<std::unique_ptr<Mailbox>>& boxes)
      : Communicator(rank, size, timeout), boxes_(boxes) {}

 private:
  void doSend(int rank, std::uint32_t tag, std::vector<std::byte> bytes) override {
    boxes_[rank]->Put(Rank(), tag, Frame(), std::move(bytes));
  }
  bool doReceive(int rank, std::uint32_t tag, Ms timeout, std::vector<std::byte>& out) override {
    return boxes_[Rank()]->Take(rank, tag, Frame(), timeout, out, Who());
  }
  void doSetFrame(std::uint64_t frame) override { boxes_[Rank()]->Purge(frame); }

  std::vector<std::unique_ptr<Mailbox>>& boxes_;
};

}  // namespace

InProcessGroup::InProcessGroup(int size, std::chrono::milliseconds timeout) : shared_(std::make_shared<Shared>()) {
  AURA_ASSERT(size >= 1, "aura::InProcessGroup: a world of " + std::to_string(size) + " ranks");
  for (int r = 0; r < size; ++r) shared_->boxes.push_back(std::make_unique<Mailbox>());
  for (int r = 0; r < size; ++r)
    ranks_.push_back(std::make_unique<InProcessCommunicator>(r, size, timeout, shared_->boxes));
}

InProcessGroup::~InProcessGroup() = default;

Communicator& InProcessGroup::At(int rank) {
  AURA_ASSERT(rank >= 0 && rank < Size(), "aura::InProcessGroup::At(): rank " + std::to_string(rank) +
                                              " in a world of " + std::to_string(Size()));
  return *ranks_[std::size_t(rank)];
}

// --- TCP -------------------------------------------------------------------------
//
// A Pixels message is the data followed by an 8-byte trailer: u32 source rank,
// u32 tag (a trailer, not a header, so neither side moves the pixels). The
// frame is the message header's. Each connection starts with one Pixels
// message whose tag is kIdentifyTag and whose data is empty: it names the
// connecting rank before the accepting side starts reading for it.

namespace {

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
        hello{net::kProtocolVersion, net::Role::Slave, options.token, "compositing " + rankText(rank)},
        listener(bound ? std::move(bound) : ListenForPeers(options)),
        out(std::size_t(size)) {}

  int rank;
  int size;
  Options options;
  net::Hello hello;
  Mailbox mailbox;
  std::unique_ptr<net::Listener> listener;
  std::vector<net::Endpoint> peers;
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
    const std::string from = rankText(source);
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
    const net::Endpoint& e = peers[std::size_t(to)];
    try {
      c = net::Connection::Connect(e.host, e.port, hello, options.timeout, net::kMaxHandshakeBytes);
      std::vector<std::byte> identify;
      appendTrailer(identify, rank, kIdentifyTag);
      c->Send(net::Message{net::MessageType::Pixels, 0, std::move(identify)});
      // Counted from here, as the reader on the other side counts: the
      // handshake and the identification are no one's frame traffic.
      c->SetMonitor(monitor);
    } catch (const net::NetError& err) {
      c.reset();
      throw net::NetError(who + ": send to " + rankText(to) + ": " + err.what());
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
                                         options.maxMessageBytes);
}

TcpCommunicator::TcpCommunicator(int rank, int size, Options options, std::unique_ptr<net::Listener> bound)
    : Communicator(rank, size, options.timeout),
      impl_(std::make_unique<Impl>(rank, size, std::move(options), std::move(bound))) {
  impl_->acceptor = std::thread([impl = impl_.get()] { impl->acceptLoop(); });
}

TcpCommunicator::~TcpCommunicator() = default;

std::uint16_t TcpCommunicator::Port() const { return impl_->listener->Port(); }

void TcpCommunicator::SetPeers(std::vector<net::Endpoint> peers) {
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
    throw net::NetError(Who() + ": send to " + rankText(rank) + ": " + e.what());
  }
}

bool TcpCommunicator::doReceive(int rank, std::uint32_t tag, std::chrono::milliseconds timeout,
                                std::vector<std::byte>& out) {
  return impl_->mailbox.Take(rank, tag, Frame(), timeout, out, Who());
}

void TcpCommunicator::doSetFrame(std::uint64_t frame) { impl_->mailbox.Purge(frame); }

void TcpCommunicator::doSetMonitor(PerformanceMonitor* monitor) {
  {
    std::lock_guard lock(impl_->monitorMutex);
    impl_->monitor = monitor;
  }
  for (auto& c : impl_->out)
    if (c) c->SetMonitor(monitor);
}

}  // namespace aura
