#include "core/compositing/Mailbox.h"

#include <iterator>

#include "core/compositing/Communicator.h"
#include "core/net/Message.h"

namespace aura {

void Mailbox::Put(int source, std::uint32_t tag, std::uint64_t frame, std::vector<std::byte> bytes) {
  {
    std::lock_guard lock(mutex_);
    if (frame < floor_) return;  // a straggler of an abandoned frame
    queues_[{source, tag}].push_back(Entry{frame, std::move(bytes)});
  }
  ready_.notify_all();
}

bool Mailbox::Take(int source, std::uint32_t tag, std::uint64_t frame, std::chrono::milliseconds timeout,
                   std::vector<std::byte>& out, const std::string& who) {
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
      throw net::NetError(who + ": receive from " + RankText(source) + " failed: " + f->second);
    if (last) return false;
    // One more look after a time-out: a message may have come with it.
    last = ready_.wait_until(lock, deadline) == std::cv_status::timeout;
  }
}

void Mailbox::Purge(std::uint64_t frame) {
  std::lock_guard lock(mutex_);
  floor_ = frame;
  for (auto it = queues_.begin(); it != queues_.end();) {
    std::erase_if(it->second, [&](const Entry& e) { return e.frame < frame; });
    it = it->second.empty() ? queues_.erase(it) : std::next(it);
  }
}

void Mailbox::Fail(int source, std::string reason) {
  {
    std::lock_guard lock(mutex_);
    failures_[source] = std::move(reason);
  }
  ready_.notify_all();
}

void Mailbox::ClearFailure(int source) {
  std::lock_guard lock(mutex_);
  failures_.erase(source);
}

}  // namespace aura
