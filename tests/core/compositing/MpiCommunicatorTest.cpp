// The MPI communicator between two real MPI processes: CTest runs this
// under mpirun -np 2 (tests/CMakeLists.txt), and each rank runs every test.
// Messages arrive by tag and frame, a stale frame's are dropped, a receive
// times out, an oversized message is refused, and the ranks must be MPI's.
#include <gtest/gtest.h>
#include <mpi.h>

#include <chrono>
#include <cstring>
#include <string>

#include "core/compositing/MpiCommunicator.h"
#include "core/net/Message.h"

namespace aura {
namespace {

using Ms = std::chrono::milliseconds;

int mpiRank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

std::vector<std::byte> bytesOf(const std::string& text) {
  std::vector<std::byte> out(text.size());
  std::memcpy(out.data(), text.data(), text.size());
  return out;
}

std::string textOf(const std::vector<std::byte>& bytes) {
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const net::NetError& e) {
    return e.what();
  }
  return "";
}

TEST(MpiCommunicator, messagesArriveByTagInTheirFrame) {
  MpiCommunicator comm(mpiRank(), 2, {Ms(5000), 1 << 20});
  const int peer = 1 - comm.Rank();
  comm.SetFrame(1);
  comm.Send(peer, 3, bytesOf("stale"));  // never received: dropped with frame 1
  MPI_Barrier(MPI_COMM_WORLD);
  comm.SetFrame(2);
  // Sent in either order, taken by tag; 100 KiB goes by rendezvous, not eagerly.
  const std::string big(100 << 10, char('a' + comm.Rank()));
  comm.Send(peer, 4, bytesOf(big));
  comm.Send(peer, 3, bytesOf("three from " + std::to_string(comm.Rank())));
  EXPECT_EQ(textOf(comm.Receive(peer, 3)), "three from " + std::to_string(peer));
  EXPECT_EQ(textOf(comm.Receive(peer, 4)), std::string(100 << 10, char('a' + peer)));
  EXPECT_EQ(comm.MessagesReceived(), 2u);
  EXPECT_EQ(comm.BytesSent(), 5u + big.size() + 12u);
}

TEST(MpiCommunicator, aReceiveTimesOutNamingThePeer) {
  MpiCommunicator comm(mpiRank(), 2, {Ms(200), 1 << 20});
  const auto start = std::chrono::steady_clock::now();
  const std::string error = errorOf([&] { comm.Receive(1 - comm.Rank(), 9); });
  EXPECT_NE(error.find("rank " + std::to_string(comm.Rank()) + ": receive from rank " +
                       std::to_string(1 - comm.Rank()) + " timed out after 200 ms (tag 9)"),
            std::string::npos)
      << error;
  EXPECT_GE(std::chrono::steady_clock::now() - start, Ms(200));
  MPI_Barrier(MPI_COMM_WORLD);
}

TEST(MpiCommunicator, aMessageOverTheReceiversLimitIsRefused) {
  // Rank 1 takes at most 1000 bytes; rank 0 sends it 1001, then 1000.
  MpiCommunicator comm(mpiRank(), 2, {Ms(5000), 1000});
  if (comm.Rank() == 0) {
    comm.Send(1, 1, std::vector<std::byte>(1001));
    comm.Send(1, 2, std::vector<std::byte>(1000));
  } else {
    const std::string error = errorOf([&] { comm.Receive(0, 1); });
    EXPECT_NE(error.find("a message of 1013 bytes from rank 0, over the limit of 1000 bytes"), std::string::npos)
        << error;
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

TEST(MpiCommunicator, theRanksMustBeMpisRanks) {
  const std::string swapped = errorOf([] { MpiCommunicator comm(1 - mpiRank(), 2, {}); });
  EXPECT_NE(swapped.find("MPI has this process as rank " + std::to_string(mpiRank()) + " of 2"), std::string::npos)
      << swapped;
  const std::string bigger = errorOf([] { MpiCommunicator comm(mpiRank(), 3, {}); });
  EXPECT_NE(bigger.find("rank " + std::to_string(mpiRank()) + " of 3: MPI has this process as rank"),
            std::string::npos)
      << bigger;
  MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace
}  // namespace aura

// MPI is the program's: each communicator finds it initialised and leaves it so.
int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  int anyFailed = 0;
  MPI_Allreduce(&failed, &anyFailed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return anyFailed;
}
