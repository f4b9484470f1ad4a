// How compositing strategies reach the other ranks: tagged byte messages
// between ranks, blocking receives with a timeout. Two implementations: an
// in-process group (InProcessGroup.h: n ranks as threads, for tests), TCP
// (TcpCommunicator.h) and MPI (MpiCommunicator.h, with AURA_WITH_MPI). docs/compositing/common.md describes the wire
// format.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace aura {

class PerformanceMonitor;

// Spare capacity a send buffer should have (PackRegion's spareCapacity) so
// that the TCP (8 bytes) and MPI (12 bytes) communicators append their
// trailers without copying the pixels.
inline constexpr std::size_t kSendSpare = 16;

// One rank's end. Not thread-safe: one thread at a time calls Send and
// Receive (the TCP implementation's own threads only fill its mailbox).
// Every message carries the current frame (SetFrame): a receive takes only
// messages of the current frame, and messages of older frames (left behind
// by a failed frame) are dropped. Every failure is a net::NetError whose
// text starts with this rank and names the peer rank, e.g.
// "rank 0: receive from rank 2 timed out after 200 ms (tag 1)".
class Communicator {
 public:
  virtual ~Communicator();
  Communicator(const Communicator&) = delete;
  Communicator& operator=(const Communicator&) = delete;

  int Rank() const { return rank_; }
  int Size() const { return size_; }

  // Queues `bytes` for `rank` (not this one) under `tag`; returns without
  // waiting for the receiver. Tags below kMaxTag.
  void Send(int rank, std::uint32_t tag, std::vector<std::byte> bytes);
  // The oldest message from `rank` with `tag` in the current frame; waits up
  // to Timeout() for it.
  std::vector<std::byte> Receive(int rank, std::uint32_t tag);

  // The measured bytes per second of the link from this rank to `rank`
  // (the kernel's delivery rate for TCP); nothing if unknown, not yet sent
  // on, or not measurable (in process, MPI). compress="auto" decides by it.
  std::optional<double> LinkRate(int rank) const { return doLinkRate(rank); }

  void SetFrame(std::uint64_t frame);
  std::uint64_t Frame() const { return frame_; }
  void SetTimeout(std::chrono::milliseconds timeout) { timeout_ = timeout; }
  std::chrono::milliseconds Timeout() const { return timeout_; }

  // Payload bytes given to Send / returned by Receive (no framing), since
  // construction or ResetCounters().
  std::uint64_t BytesSent() const { return bytesSent_; }
  std::uint64_t BytesReceived() const { return bytesReceived_; }
  std::uint64_t MessagesSent() const { return messagesSent_; }
  std::uint64_t MessagesReceived() const { return messagesReceived_; }
  void ResetCounters();

  // Times each Send and Receive as the scopes "step<tag>_send" and
  // "step<tag>_receive" (the strategies tag messages by step), and, for TCP,
  // counts the bytes on the wire. Null: off. Call it on the thread that
  // sends and receives.
  void SetMonitor(PerformanceMonitor* monitor);
  PerformanceMonitor* Monitor() const { return monitor_; }

  static constexpr std::uint32_t kMaxTag = 0xFFFFFFF0u;  // tags above are the communicators' own

 protected:
  Communicator(int rank, int size, std::chrono::milliseconds timeout);
  std::string Who() const;  // "rank 3"

 private:
  virtual void doSend(int rank, std::uint32_t tag, std::vector<std::byte> bytes) = 0;
  // Nothing if no message came within the timeout; throws NetError if the
  // link to `rank` failed.
  virtual bool doReceive(int rank, std::uint32_t tag, std::chrono::milliseconds timeout,
                         std::vector<std::byte>& out) = 0;
  virtual void doSetFrame(std::uint64_t frame) = 0;
  virtual void doSetMonitor(PerformanceMonitor*) {}
  virtual std::optional<double> doLinkRate(int) const { return std::nullopt; }

  int rank_;
  int size_;
  std::uint64_t frame_ = 0;
  std::chrono::milliseconds timeout_;
  PerformanceMonitor* monitor_ = nullptr;
  std::uint64_t bytesSent_ = 0, bytesReceived_ = 0, messagesSent_ = 0, messagesReceived_ = 0;
};

// "rank 3": how every message names a rank.
std::string RankText(int rank);

}  // namespace aura
