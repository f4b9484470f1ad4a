#include "core/compositing/Communicator.h"

#include <utility>

#include "aura/Error.h"
#include "core/net/Message.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {

std::string RankText(int rank) { return "rank " + std::to_string(rank); }

Communicator::Communicator(int rank, int size, std::chrono::milliseconds timeout)
    : rank_(rank), size_(size), timeout_(timeout) {
  AURA_ASSERT(size >= 1 && rank >= 0 && rank < size,
              "aura::Communicator: rank " + std::to_string(rank) + " in a world of " + std::to_string(size));
}

Communicator::~Communicator() = default;

std::string Communicator::Who() const { return RankText(rank_); }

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
    throw net::NetError(Who() + ": receive from " + RankText(rank) + " timed out after " +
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

}  // namespace aura
