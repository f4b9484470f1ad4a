// The messages that arrived for one rank, shared by the in-process and TCP
// communicators.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace aura {

// Messages by (source, tag), each with the frame it was sent in. Filled by
// senders (in process) or reader threads (TCP), taken by the rank's own
// thread.
class Mailbox {
 public:
  void Put(int source, std::uint32_t tag, std::uint64_t frame, std::vector<std::byte> bytes);
  // The oldest message of `frame` from `source` with `tag`; false on time-out.
  // Throws NetError (prefixed by `who`) if the link from `source` failed and
  // nothing is queued.
  bool Take(int source, std::uint32_t tag, std::uint64_t frame, std::chrono::milliseconds timeout,
            std::vector<std::byte>& out, const std::string& who);
  // Drops every message of a frame before `frame`, now and when it arrives.
  void Purge(std::uint64_t frame);
  // The link from `source` failed: a Take that finds nothing from it throws,
  // naming `reason`.
  void Fail(int source, std::string reason);
  void ClearFailure(int source);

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

}  // namespace aura
