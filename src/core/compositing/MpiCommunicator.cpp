#include "core/compositing/MpiCommunicator.h"

#include <mpi.h>
#include <sched.h>

#include <climits>
#include <cstdlib>
#include <cstring>
#include <list>
#include <thread>
#include <utility>

#include "aura/Error.h"
#include "core/compositing/Mailbox.h"
#include "core/net/Message.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {

// A message is the data followed by a 12-byte trailer: u32 tag, u64 frame
// (a trailer, so that neither side moves the pixels). The source is MPI's.

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMpiTag = 0x4155;  // every message of ours, on our own duplicate of MPI_COMM_WORLD
constexpr std::size_t kTrailer = 12;
// How a waiting rank polls. First without a pause, as MPI's own waits do: a
// message between ranks with cores of their own completes within
// microseconds, and a sleep would add its timer slack to every step. Then it
// yields its core to ranks that share it, and at last sleeps, short against a
// compositing step.
class Backoff {
 public:
  void Pause() {
    ++polls_;
    if (polls_ <= kSpins) return;
    if (polls_ <= kSpins + kYields) {
      sched_yield();
      return;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }

 private:
  static constexpr int kSpins = 200, kYields = 2000;
  int polls_ = 0;
};

std::string mpiText(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int n = 0;
  MPI_Error_string(code, text, &n);
  return std::string(text, std::size_t(n));
}

void appendTrailer(std::vector<std::byte>& bytes, std::uint32_t tag, std::uint64_t frame) {
  const auto n = bytes.size();
  bytes.resize(n + kTrailer);
  std::memcpy(bytes.data() + n, &tag, 4);
  std::memcpy(bytes.data() + n + 4, &frame, 8);
}

void takeTrailer(std::vector<std::byte>& bytes, std::uint32_t& tag, std::uint64_t& frame) {
  const auto n = bytes.size() - kTrailer;
  std::memcpy(&tag, bytes.data() + n, 4);
  std::memcpy(&frame, bytes.data() + n + 4, 8);
  bytes.resize(n);
}

}  // namespace

struct MpiCommunicator::Impl {
  struct Pending {
    MPI_Request request;
    std::vector<std::byte> bytes;  // MPI reads them until the request completes
  };

  Impl(std::string who, Options o) : who(std::move(who)), options(o) {}

  std::string who;
  Options options;
  bool ownsMpi = false;  // we initialised MPI, so we finalise it
  bool joined = false;   // every rank duplicated the communicator
  MPI_Comm comm = MPI_COMM_NULL;
  Mailbox mailbox;
  std::list<Pending> pending;
  PerformanceMonitor* monitor = nullptr;

  // `what`, and the peer when there is one, e.g. "send to rank 2"; the text
  // is built only on failure, since the waits call this for every poll.
  void check(int code, const char* what, int peer = -1) const {
    if (code != MPI_SUCCESS)
      throw net::NetError(who + ": " + what + (peer >= 0 ? " " + RankText(peer) : "") + ": " + mpiText(code));
  }

  // Everything that arrived goes into the mailbox, oversized messages
  // become a failure of their sender's link.
  void drain() {
    for (;;) {
      int flag = 0;
      MPI_Message message;
      MPI_Status status;
      check(MPI_Improbe(MPI_ANY_SOURCE, kMpiTag, comm, &flag, &message, &status), "MPI_Improbe");
      if (!flag) return;
      int count = 0;
      check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
      const int source = status.MPI_SOURCE;
      if (std::size_t(count) < kTrailer || std::size_t(count) - kTrailer > options.maxMessageBytes) {
        // Received into nothing (MPI reports the truncation), so it is gone.
        MPI_Mrecv(nullptr, 0, MPI_BYTE, &message, MPI_STATUS_IGNORE);
        mailbox.Fail(source, "a message of " + std::to_string(count) + " bytes from " + RankText(source) +
                                 (std::size_t(count) < kTrailer
                                      ? ", shorter than its trailer"
                                      : ", over the limit of " + std::to_string(options.maxMessageBytes) +
                                            " bytes (Server.maxMessageBytes)"));
        continue;
      }
      std::vector<std::byte> bytes(std::size_t(count), std::byte{0});
      MPI_Request request;
      check(MPI_Imrecv(bytes.data(), count, MPI_BYTE, &message, &request), "receive from", source);
      // The data of a long message comes once the sender's MPI moves it.
      const auto deadline = Clock::now() + options.timeout;
      Backoff backoff;
      for (int done = 0;;) {
        check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "receive from", source);
        if (done) break;
        if (Clock::now() >= deadline) {
          MPI_Cancel(&request);
          MPI_Request_free(&request);
          throw net::NetError(who + ": receive from " + RankText(source) + ": a message of " + std::to_string(count) +
                              " bytes did not complete within " + std::to_string(options.timeout.count()) + " ms");
        }
        backoff.Pause();
      }
      if (monitor) monitor->AddBytesReceived(std::uint64_t(count));
      std::uint32_t tag = 0;
      std::uint64_t frame = 0;
      takeTrailer(bytes, tag, frame);
      mailbox.Put(source, tag, frame, std::move(bytes));
    }
  }

  // Frees the buffers of the sends that completed.
  void reap() {
    for (auto it = pending.begin(); it != pending.end();) {
      int done = 0;
      check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      it = done ? pending.erase(it) : std::next(it);
    }
  }

  // The peers' sends to us complete only while we receive, ours while they
  // do: both go on until ours are out or the timeout ends; the rest is
  // cancelled.
  void flush() noexcept {
    const auto deadline = Clock::now() + options.timeout;
    try {
      Backoff backoff;
      while (!pending.empty() && Clock::now() < deadline) {
        drain();
        reap();
        backoff.Pause();
      }
    } catch (const net::NetError&) {
      // MPI failed: cancel what is left.
    }
    for (Pending& p : pending) {
      MPI_Cancel(&p.request);
      MPI_Request_free(&p.request);
    }
    pending.clear();
  }

  ~Impl() {
    if (joined) {
      flush();
      MPI_Comm_free(&comm);
    }
    // Not after a failed join: MPI_Finalize would wait for ranks that may
    // never come. Exiting without it makes mpirun end the others.
    if (ownsMpi && joined) MPI_Finalize();
  }
};

void MpiCommunicator::RequireMpiLaunch() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return;
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(var)) return;
  throw net::NetError(
      "SortLast transport=\"mpi\": this process was not started by mpirun (none of OMPI_COMM_WORLD_SIZE, "
      "PMIX_RANK, PMI_RANK is set); start the slaves with mpirun -np N (aura-launch --mpirun), or use "
      "transport=\"tcp\"");
}

MpiCommunicator::MpiCommunicator(int rank, int size, Options options)
    : Communicator(rank, size, options.timeout), impl_(std::make_unique<Impl>(Who(), options)) {
  int finalised = 0, initialised = 0;
  MPI_Finalized(&finalised);
  if (finalised) throw net::NetError(Who() + ": MPI was finalised already (one MpiCommunicator per MPI session)");
  MPI_Initialized(&initialised);
  if (!initialised) {
    RequireMpiLaunch();
    int provided = 0;
    impl_->check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
    impl_->ownsMpi = true;
    if (provided < MPI_THREAD_SERIALIZED)
      throw net::NetError(Who() + ": this MPI offers no MPI_THREAD_SERIALIZED (level " + std::to_string(provided) +
                          ")");
  }
  int mpiRank = 0, mpiSize = 0;
  impl_->check(MPI_Comm_rank(MPI_COMM_WORLD, &mpiRank), "MPI_Comm_rank");
  impl_->check(MPI_Comm_size(MPI_COMM_WORLD, &mpiSize), "MPI_Comm_size");
  if (mpiRank != rank || mpiSize != size)
    throw net::NetError(Who() + " of " + std::to_string(size) + ": MPI has this process as rank " +
                        std::to_string(mpiRank) + " of " + std::to_string(mpiSize) +
                        "; the ranks must agree (mpirun -np " + std::to_string(size) +
                        " with the ARS expecting as many slaves, and no --rank-hint other than MPI's)");
  // A duplicate keeps our messages apart from the program's; idup, so that
  // the wait for the other ranks has a deadline.
  MPI_Request join;
  impl_->check(MPI_Comm_idup(MPI_COMM_WORLD, &impl_->comm, &join), "MPI_Comm_idup");
  const auto deadline = Clock::now() + options.timeout;
  Backoff backoff;
  for (int done = 0;;) {
    impl_->check(MPI_Test(&join, &done, MPI_STATUS_IGNORE), "MPI_Comm_idup");
    if (done) break;
    if (Clock::now() >= deadline)
      throw net::NetError(Who() + ": the other MPI ranks did not join within " + std::to_string(options.timeout.count()) +
                          " ms");
    backoff.Pause();
  }
  impl_->joined = true;
  impl_->check(MPI_Comm_set_errhandler(impl_->comm, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
}

MpiCommunicator::~MpiCommunicator() = default;

void MpiCommunicator::doSend(int rank, std::uint32_t tag, std::vector<std::byte> bytes) {
  if (bytes.size() > std::size_t(INT_MAX) - kTrailer)
    throw net::NetError(Who() + ": send to " + RankText(rank) + ": " + std::to_string(bytes.size()) +
                        " bytes, more than one MPI message holds");
  appendTrailer(bytes, tag, Frame());
  Impl::Pending& p = impl_->pending.emplace_back(Impl::Pending{MPI_REQUEST_NULL, std::move(bytes)});
  const int count = int(p.bytes.size());
  const int code = MPI_Isend(p.bytes.data(), count, MPI_BYTE, rank, kMpiTag, impl_->comm, &p.request);
  if (code != MPI_SUCCESS) {
    impl_->pending.pop_back();
    throw net::NetError(Who() + ": send to " + RankText(rank) + ": " + mpiText(code));
  }
  if (impl_->monitor) impl_->monitor->AddBytesSent(std::uint64_t(count));
  // Until it went: over a network MPI moves a long message only while the
  // sender calls into it, and after its last send a rank may not call MPI
  // again this frame. Receiving meanwhile, so partners that send to each
  // other at once both get on.
  const auto deadline = Clock::now() + Timeout();
  Backoff backoff;
  for (int done = 0;;) {
    impl_->check(MPI_Test(&p.request, &done, MPI_STATUS_IGNORE), "send to", rank);
    if (done) break;
    if (Clock::now() >= deadline)
      throw net::NetError(Who() + ": send to " + RankText(rank) + " did not complete within " +
                          std::to_string(Timeout().count()) + " ms (tag " + std::to_string(tag) + ")");
    impl_->drain();
    backoff.Pause();
  }
  impl_->pending.pop_back();
}

bool MpiCommunicator::doReceive(int rank, std::uint32_t tag, std::chrono::milliseconds timeout,
                                std::vector<std::byte>& out) {
  const auto deadline = Clock::now() + timeout;
  Backoff backoff;
  for (;;) {
    impl_->drain();
    impl_->reap();
    if (impl_->mailbox.Take(rank, tag, Frame(), std::chrono::milliseconds(0), out, impl_->who)) return true;
    if (Clock::now() >= deadline) return false;
    backoff.Pause();
  }
}

void MpiCommunicator::doSetFrame(std::uint64_t frame) {
  impl_->mailbox.Purge(frame);
  impl_->reap();
}

void MpiCommunicator::doSetMonitor(PerformanceMonitor* monitor) { impl_->monitor = monitor; }

}  // namespace aura
