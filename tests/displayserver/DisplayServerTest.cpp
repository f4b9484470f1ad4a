// The real aura-display process over real sockets: fake ranks send their
// DisplayTiles, a fake master collects the FrameDone acknowledgements.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "aura/Config.h"
#include "core/cluster/FramePackets.h"
#include "core/compositing/OverKernels.h"
#include "core/net/Connection.h"
#include "displayserver/FrameAssembly.h"
#include "support/TestSupport.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

using Ms = std::chrono::milliseconds;
using test::Rgba;

constexpr unsigned kW = 16, kH = 12;
constexpr unsigned kTimeoutMs = 500;

// Rank k's colour in frame f.
Rgba colour(unsigned rank, std::uint64_t frame) {
  return {std::uint8_t(20 * (rank + 1)), std::uint8_t(100 + 50 * frame), 7, 255};
}

// A running aura-display on an ephemeral port, killed when the test ends.
class Display {
 public:
  // serverAttributes: more <Server> attributes, e.g. " idleTimeoutMs=\"600\"".
  explicit Display(const std::string& name, const std::string& serverAttributes = "")
      : dir_(test::TempDir("display-" + name)) {
    const std::string configPath = dir_ + "/aura.cfg";
    std::ofstream(configPath) << "<Aura>\n  <Display width=\"" << kW << "\" height=\"" << kH
                              << "\"/>\n  <Server token=\"display-test\" timeoutMs=\"" << kTimeoutMs
                              << "\"" << serverAttributes << "/>\n</Aura>\n";
    config_ = LoadConfig(configPath);
    process_ = std::make_unique<test::Process>(
        std::vector<std::string>{std::string(AURA_BINARY_DIR) + "/apps/aura-display", "--config", configPath, "--out",
                                 Frames()},
        dir_ + "/display.log");
    const std::string marker = "aura-display: listening on 127.0.0.1:";
    if (!process_->WaitForLog(marker, 10)) throw std::runtime_error("aura-display did not start:\n" + Log());
    const std::string log = Log();
    port_ = std::uint16_t(std::stoi(log.substr(log.find(marker) + marker.size())));
  }

  std::string Frames() const { return dir_ + "/frames"; }
  std::string FramePath(std::uint64_t frame) const {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.png", int(frame));
    return Frames() + name;
  }
  std::string Log() const { return process_->Log(); }
  test::Process& Process() { return *process_; }

  std::unique_ptr<net::Connection> Connect(net::Role role, const std::string& name, const std::string& token = "") {
    const net::Hello hello{net::kProtocolVersion, role, token.empty() ? config_.server.token : token, name};
    auto c = net::Connection::Connect("127.0.0.1", port_, hello, Ms(2000), 64u << 20);
    // As the master's transmit does: the display drops a silent master.
    if (role == net::Role::Master) c->StartHeartbeat(Ms(kTimeoutMs));
    return c;
  }

 private:
  std::string dir_;
  Config config_;
  std::unique_ptr<test::Process> process_;
  std::uint16_t port_ = 0;
};

std::vector<std::unique_ptr<net::Connection>> connectRanks(Display& display, unsigned n) {
  std::vector<std::unique_ptr<net::Connection>> ranks;
  for (unsigned k = 0; k < n; ++k) ranks.push_back(display.Connect(net::Role::Slave, "slave " + std::to_string(k)));
  return ranks;
}

// Finished strips, as binary swap or direct send leave them.
void sendStrips(std::vector<std::unique_ptr<net::Connection>>& ranks, std::uint64_t frame) {
  const auto n = std::uint32_t(ranks.size());
  for (std::uint32_t k = n; k-- > 0;) {  // the last rank first: the order must not matter
    const Region strip = StripRegion(k, n, kW, kH);
    const DisplayPiece piece{k, n, kW, kH, Image::Format::RGBA8,
                             {Tile{strip, test::Solid(strip.w, strip.h, colour(k, frame)), Tile::kFinalLayer}}};
    ranks[k]->Send(PackDisplayTiles(piece, frame));
  }
}

std::uint64_t receiveFrameDone(net::Connection& master) {
  master.SetTimeout(Ms(3000));
  const net::Message m = master.Receive();
  EXPECT_EQ(m.type, net::MessageType::FrameDone);
  EXPECT_TRUE(UnpackFrameDone(m).empty());
  return m.frame;
}

class DisplayServerTiles : public ::testing::TestWithParam<unsigned> {};

TEST_P(DisplayServerTiles, stripsOfEveryRankArePresentedAndAcknowledged) {
  const unsigned n = GetParam();
  Display display("tiles-" + std::to_string(n));
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, n);
  for (std::uint64_t frame = 0; frame < 2; ++frame) {
    sendStrips(ranks, frame);
    EXPECT_EQ(receiveFrameDone(*master), frame);
    const Image image = Image::ReadPng(display.FramePath(frame));
    ASSERT_EQ(image.Width(), kW);
    ASSERT_EQ(image.Height(), kH);
    for (unsigned k = 0; k < n; ++k) {
      const Region strip = StripRegion(k, n, kW, kH);
      if (strip.Empty()) continue;
      EXPECT_EQ(test::PixelAt(image, 0, strip.y), colour(k, frame)) << "frame " << frame << " rank " << k;
      EXPECT_EQ(test::PixelAt(image, kW - 1, strip.y + strip.h - 1), colour(k, frame)) << "frame " << frame << " rank " << k;
    }
  }
  display.Process().Kill(SIGTERM);
  EXPECT_EQ(display.Process().Wait(5), 0) << display.Log();
  EXPECT_NE(display.Log().find("aura-display: stopping (SIGTERM)"), std::string::npos) << display.Log();
}

INSTANTIATE_TEST_SUITE_P(Ranks, DisplayServerTiles, ::testing::Values(1u, 3u, 4u),
                         [](const auto& info) { return std::to_string(info.param) + "ranks"; });

TEST(DisplayServer, normalModeLayersAreCompositedBackToFront) {
  Display display("normal");
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, 3);
  const Region all{0, 0, kW, kH};
  // Rank k is at position 2 - k of the visibility order: rank 2 (red) farthest.
  const std::array<Rgba, 3> colours{Rgba{0, 0, 128, 128}, Rgba{0, 0, 0, 0}, Rgba{255, 0, 0, 255}};
  for (std::uint64_t frame = 0; frame < 2; ++frame) {
    for (std::uint32_t k = 0; k < 3; ++k) {
      Image pixels = test::Solid(kW, kH, colours[k]);
      if (k == 1)  // the middle layer: opaque green in its left half only
        for (unsigned y = 0; y < kH; ++y)
          for (unsigned x = 0; x < kW / 2; ++x) std::memcpy(pixels.Data() + (y * kW + x) * 4, Rgba{0, 255, 0, 255}.data(), 4);
      const int layer = int(2 - k);
      // Frame 1 swaps the two front layers: the blue is then behind the green.
      const int position = frame == 1 && layer > 0 ? 3 - layer : layer;
      ranks[k]->Send(PackDisplayTiles(DisplayPiece{k, 3, kW, kH, Image::Format::RGBA8, {Tile{all, pixels, position}}}, frame));
    }
    EXPECT_EQ(receiveFrameDone(*master), frame);
  }
  const std::uint8_t behind = MulDiv255(255, 255 - 128);
  const Image first = Image::ReadPng(display.FramePath(0));
  EXPECT_EQ(test::PixelAt(first, 0, 0), (Rgba{0, behind, 128, 255}));  // blue over green over red
  EXPECT_EQ(test::PixelAt(first, kW - 1, 0), (Rgba{behind, 0, 128, 255}));  // blue over red
  const Image second = Image::ReadPng(display.FramePath(1));
  EXPECT_EQ(test::PixelAt(second, 0, 0), (Rgba{0, 255, 0, 255}));  // opaque green in front of blue
  EXPECT_EQ(test::PixelAt(second, kW - 1, 0), (Rgba{behind, 0, 128, 255}));
}

TEST(DisplayServer, missingRankIsReportedAndTheFrameIsNotPresented) {
  Display display("missing");
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, 3);
  const auto start = std::chrono::steady_clock::now();
  for (std::uint32_t k = 0; k < 2; ++k) {
    const Region strip = StripRegion(k, 3, kW, kH);
    ranks[k]->Send(PackDisplayTiles(
        DisplayPiece{k, 3, kW, kH, Image::Format::RGBA8, {Tile{strip, test::Solid(strip.w, strip.h, colour(k, 0)), -1}}}, 0));
  }
  ASSERT_TRUE(display.Process().WaitForLog("aura-display: frame 0 incomplete after ", 3)) << display.Log();
  const auto waited = std::chrono::duration_cast<Ms>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(waited, long(kTimeoutMs) - 50);
  EXPECT_LT(waited, 2500);
  EXPECT_NE(display.Log().find(" ms: missing ranks 2\n"), std::string::npos) << display.Log();
  EXPECT_FALSE(std::filesystem::exists(display.FramePath(0)));
  EXPECT_FALSE(master->Poll(Ms(100)).has_value());  // no acknowledgement
}

// A screenshot of a frame that never completes is not written, and the log
// says so rather than leaving the user to wonder.
TEST(DisplayServer, aScreenshotOfADroppedFrameIsLoggedAsNotWritten) {
  Display display("screenshot-dropped");
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, 2);
  master->Send(net::Message{net::MessageType::Screenshot, 0, {}});
  const Region strip = StripRegion(0, 2, kW, kH);
  ranks[0]->Send(PackDisplayTiles(
      DisplayPiece{0, 2, kW, kH, Image::Format::RGBA8, {Tile{strip, test::Solid(strip.w, strip.h, colour(0, 0)), -1}}}, 0));
  ASSERT_TRUE(display.Process().WaitForLog("aura-display: screenshot: frame 0 was dropped; none written\n", 3))
      << display.Log();
  EXPECT_NE(display.Log().find("aura-display: frame 0 incomplete after "), std::string::npos) << display.Log();
  EXPECT_FALSE(std::filesystem::exists(display.Frames() + "/screenshot_0000.png"));
}

TEST(DisplayServer, wrongTokenIsRefusedWhileTheSessionGoesOn) {
  Display display("token");
  auto master = display.Connect(net::Role::Master, "master");
  try {
    display.Connect(net::Role::Slave, "intruder", "not-the-token");
    FAIL() << "a wrong token was accepted";
  } catch (const net::NetError& e) {
    EXPECT_NE(std::string(e.what()).find(": the peer did not prove the session token"), std::string::npos) << e.what();
  }
  auto ranks = connectRanks(display, 1);
  sendStrips(ranks, 0);
  EXPECT_EQ(receiveFrameDone(*master), 0u);
  EXPECT_TRUE(std::filesystem::exists(display.FramePath(0)));
}

// The master's Screenshot names a frame: the display writes that composited
// frame next to its frames, and no other; one with a payload is refused.
TEST(DisplayServer, aScreenshotIsTheCompositedFrameTheMasterNamed) {
  Display display("screenshot");
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, 2);
  master->Send(net::Message{net::MessageType::Screenshot, 1, {}});
  for (std::uint64_t frame = 0; frame < 2; ++frame) {
    sendStrips(ranks, frame);
    EXPECT_EQ(receiveFrameDone(*master), frame);
  }
  const std::string shot = display.Frames() + "/screenshot_0001.png";
  EXPECT_NE(display.Log().find("aura-display: screenshot: " + shot + "\n"), std::string::npos) << display.Log();
  EXPECT_EQ(test::Compare(Image::ReadPng(shot), Image::ReadPng(display.FramePath(1))).max, 0);
  EXPECT_FALSE(std::filesystem::exists(display.Frames() + "/screenshot_0000.png"));

  master->Send(net::Message{net::MessageType::Screenshot, 2, std::vector<std::byte>(3, std::byte{1})});
  EXPECT_TRUE(display.Process().WaitForLog(
      "(master): malformed Screenshot message: a payload of 3 bytes (expected none); closing the session", 2))
      << display.Log();
}

TEST(DisplayServer, badPieceClosesOnlyItsSession) {
  Display display("bad-piece");
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, 2);
  ranks[1]->Send(PackDisplayTiles(DisplayPiece{5, 2, kW, kH, Image::Format::RGBA8, {}}, 0));
  ranks[1]->SetTimeout(Ms(2000));
  try {
    ranks[1]->Receive();
    FAIL() << "the bad piece was accepted";
  } catch (const net::NetError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 0: rank 5 is outside the world of 2 ranks"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(display.Process().WaitForLog(
      "(slave 1): frame 0: rank 5 is outside the world of 2 ranks; closing the session", 2))
      << display.Log();
  // A replacement connection for rank 1 completes the frame.
  ranks[1] = display.Connect(net::Role::Slave, "slave 1 again");
  sendStrips(ranks, 0);
  EXPECT_EQ(receiveFrameDone(*master), 0u);
}

TEST(DisplayServer, acknowledgementsWaitForALateMasterThatEndsTheSession) {
  Display display("late-master");
  auto ranks = connectRanks(display, 2);
  sendStrips(ranks, 0);
  sendStrips(ranks, 1);
  // Both frames are written before any master is there.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (!std::filesystem::exists(display.FramePath(1)) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(Ms(20));
  auto master = display.Connect(net::Role::Master, "master");
  EXPECT_EQ(receiveFrameDone(*master), 0u);
  EXPECT_EQ(receiveFrameDone(*master), 1u);
  for (auto& rank : ranks) rank->Close();
  master->Close();  // Bye: nothing is in flight and the slaves have gone, so the display ends
  EXPECT_EQ(display.Process().Wait(3), 0) << display.Log();
  EXPECT_EQ(display.Log().find("goodbye"), std::string::npos) << display.Log();
  EXPECT_EQ(display.Log().find("still connected"), std::string::npos) << display.Log();
}

// A failing master often leaves before the display has read that a slave
// died, so the slaves get Server.timeoutMs to leave (Cluster's killed-slave
// test sees the death reported); one still there then is named and closed.
TEST(DisplayServer, aSlaveStillConnectedAfterTheMasterLeftIsNamedAndClosed) {
  Display display("master-left");
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, 3);
  sendStrips(ranks, 0);
  EXPECT_EQ(receiveFrameDone(*master), 0u);
  master->Close();
  ranks[0]->Close();
  ranks[1]->Close();
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(display.Process().Wait(3), 0) << display.Log();
  const auto waited = std::chrono::duration_cast<Ms>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(waited, long(kTimeoutMs) - 50);
  const std::string log = display.Log();
  EXPECT_NE(log.find("still connected " + std::to_string(kTimeoutMs) + " ms after the master left; closing it"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("rank 2 (127.0.0.1:"), std::string::npos) << log;
  EXPECT_EQ(log.find("rank 0 ("), std::string::npos) << log;  // ranks 0 and 1 said goodbye
  EXPECT_EQ(log.find("rank 1 ("), std::string::npos) << log;
}

// A master that dies (its socket closes without a Bye) is named at once.
TEST(DisplayServer, aMasterThatLeavesWithoutItsGoodbyeIsNamed) {
  Display display("master-lost");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto master = display.Connect(net::Role::Master, "master");
    std::_Exit(0);  // no destructor, so no Bye: the kernel closes the socket
  }
  int status = -1;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(display.Process().Wait(5), 0) << display.Log();
  const std::string log = display.Log();
  EXPECT_NE(log.find("aura-display: the master 127.0.0.1:"), std::string::npos) << log;
  EXPECT_NE(log.find(" (master) disconnected without a goodbye ("), std::string::npos) << log;
}

// A slave that fails sends its reason first (ClusterSession::ReportError):
// the display names the rank with it, and the frame's missing ranks.
TEST(DisplayServer, aSlavesReportedErrorIsLoggedWithItsRank) {
  Display display("slave-error");
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, 2);
  sendStrips(ranks, 0);
  EXPECT_EQ(receiveFrameDone(*master), 0u);
  ranks[1]->Send(net::PackText(net::MessageType::Error, "slave 1: rank 1: receive from rank 0 timed out after 500 ms"));
  ASSERT_TRUE(display.Process().WaitForLog("disconnected without a goodbye", 5)) << display.Log();
  EXPECT_NE(display.Log().find("frame 1: rank 1 (127.0.0.1:"), std::string::npos) << display.Log();
  EXPECT_NE(display.Log().find("(slave 1)) disconnected without a goodbye (peer reported an error: slave 1: rank 1: "
                               "receive from rank 0 timed out after 500 ms); missing ranks 0, 1"),
            std::string::npos)
      << display.Log();
}

// Slaves that go silent after a frame are dropped after Server.idleTimeoutMs,
// each named by its rank; the master, which only listens, stays.
TEST(DisplayServer, aSilentSlaveIsDroppedAfterTheIdleTimeoutAndNamed) {
  Display display("idle", " idleTimeoutMs=\"600\"");
  auto master = display.Connect(net::Role::Master, "master");
  auto ranks = connectRanks(display, 2);
  sendStrips(ranks, 0);
  EXPECT_EQ(receiveFrameDone(*master), 0u);
  for (const char* slave : {"(slave 0)", "(slave 1)"})
    EXPECT_TRUE(display.Process().WaitForLog(std::string(slave) + ": idle for 600 ms; closing the session\n", 3))
        << display.Log();
  for (const char* rank : {"rank 0", "rank 1"})
    EXPECT_TRUE(display.Process().WaitForLog(
        std::string("aura-display: frame 1: ") + rank + " (127.0.0.1:", 1))
        << display.Log();
  EXPECT_NE(display.Log().find(" (slave 1)) disconnected without a goodbye (idle for 600 ms); missing ranks 0, 1\n"),
            std::string::npos)
      << display.Log();
  EXPECT_TRUE(master->IsOpen());
  EXPECT_EQ(display.Log().find("(master): idle"), std::string::npos) << display.Log();
}

}  // namespace
}  // namespace aura
