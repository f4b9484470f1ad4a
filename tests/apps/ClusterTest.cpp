// The cluster runtime end to end, with real processes on loopback: ARS,
// slaves and the master (aura-volume in remote mode).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "aura/Image.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

using Clock = std::chrono::steady_clock;

// A 24x20x16 uint8 volume with structure, as MetaImage.
std::string writeVolume(const std::string& dir) {
  std::ofstream raw(dir + "/vol.raw", std::ios::binary);
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 24; ++x) raw.put(char((x * 7 + y * 5 + z * 11) % 256));
  std::ofstream mhd(dir + "/vol.mhd");
  mhd << "ObjectType = Image\nNDims = 3\nDimSize = 24 20 16\nElementType = MET_UCHAR\n"
         "ElementSpacing = 1 1 1.5\nElementDataFile = vol.raw\n";
  return dir + "/vol.mhd";
}

// The slave chain: receive, forward, then `middle`, opengl, then `after`.
std::string writeConfig(const std::string& dir, const std::string& forward, bool sortLast = false,
                        bool sendBuffer = false, const std::string& mode = "normal") {
  std::ofstream cfg(dir + "/aura.cfg");
  cfg << "<Aura>\n"
         "  <Display width=\"40\" height=\"32\"/>\n"
         "  <Server timeoutMs=\"4000\" forward=\"" << forward << "\"/>\n"
         "  <Renderer slices=\"48\" earlyTermination=\"1\"/>\n"
      << "  <SortLast mode=\"" << mode << "\"/>\n"
      << "  <Viewport type=\"remote\"><Processor name=\"transmit\" verify=\"" << (sortLast ? "off" : "on")
      << "\"/></Viewport>\n"
         "  <Viewport type=\"slave\"><Processor name=\"receive\"/><Processor name=\"forward\"/>"
      << (sortLast ? "<Processor name=\"sort_last\"/>" : "") << "<Processor name=\"opengl\"/>"
      << (sendBuffer ? "<Processor name=\"send_buffer\"/>" : "") << "</Viewport>\n"
      << "</Aura>\n";
  return dir + "/aura.cfg";
}

class Replication : public ::testing::TestWithParam<const char*> {};

TEST_P(Replication, everySlaveReplicaEqualsTheMasterAfterCameraMotion) {
  const std::string forward = GetParam();
  const std::string dir = test::TempDir("ClusterReplication-" + forward);
  const std::string cfg = writeConfig(dir, forward);
  const std::string vol = writeVolume(dir);
  test::Process launch({test::Program("aura-launch"), "-n", "4", "--config", cfg, "--dump", dir + "/dump", "--",
                        "aura-volume", "--volume", vol, "--tf", "grayscale", "--frames", "8"},
                       dir + "/launch.log");
  ASSERT_EQ(launch.Wait(90), 0) << launch.Log();
  const std::string log = launch.Log();
  // Ranks 0..3 and world size 4, from the ARS and the master.
  for (int r = 0; r < 4; ++r)
    EXPECT_NE(log.find("aura-ars: slave " + std::to_string(r) + " registered"), std::string::npos) << log;
  EXPECT_NE(log.find("session complete: 4 slaves"), std::string::npos) << log;
  EXPECT_NE(log.find("[slave 0] aura-slave: rank 0 of 4: session wired, forwarding by " + forward), std::string::npos)
      << log;
  // The master checked every slave's replica hash against its scene in every frame.
  EXPECT_NE(log.find("[master] transmit: 4 slaves;"), std::string::npos) << log;
  EXPECT_NE(log.find("8 frames verified: every replica equals the master"), std::string::npos) << log;
  // Its <SortLast> cannot take effect in this chain: rank 0 says where it is written.
  EXPECT_NE(log.find("[slave 0] aura-slave: " + cfg + ":5: warning: SortLast has no effect: the slave chain (" + cfg +
                     ":7) has no sort_last"),
            std::string::npos)
      << log;
  // Identical replicas render identical frames.
  const Image first = Image::ReadPng(dir + "/dump/rank0-frame_0007.png");
  unsigned covered = 0;
  for (unsigned y = 0; y < first.Height(); ++y)
    for (unsigned x = 0; x < first.Width(); ++x) covered += first.At(x, y).a > 0.0f;
  EXPECT_GT(covered, 50u);
  for (int r = 1; r < 4; ++r)
    EXPECT_EQ(test::Compare(first, Image::ReadPng(dir + "/dump/rank" + std::to_string(r) + "-frame_0007.png")).max, 0.0)
        << "rank " << r;
}

// sort_last on real slaves: each rank dumps its brick's image; composited
// in the order rank 0 dumped (premultiplied over, back to front) they equal
// the frame one slave renders from the whole volume.
class SortLastBricks : public ::testing::TestWithParam<int> {};

TEST_P(SortLastBricks, dumpedBricksCompositeToTheOneSlaveImage) {
  const int n = GetParam();
  const std::string dir = test::TempDir("ClusterSortLast-" + std::to_string(n));
  const std::string cfg = writeConfig(dir, "tree", true);
  const std::string vol = writeVolume(dir);
  auto run = [&](int slaves, const std::string& dump) {
    test::Process launch({test::Program("aura-launch"), "-n", std::to_string(slaves), "--config", cfg, "--dump", dump,
                          "--", "aura-volume", "--volume", vol, "--tf", "grayscale", "--frames", "3"},
                         dump + ".log");
    ASSERT_EQ(launch.Wait(90), 0) << launch.Log();
  };
  run(1, dir + "/whole");
  run(n, dir + "/bricks");
  for (int f = 0; f < 3; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d", f);
    const Image whole = Image::ReadPng(dir + "/whole/rank0-" + name + ".png");
    std::ifstream orderFile(dir + "/bricks/order-" + name + ".txt");
    std::vector<int> order;
    for (int r; orderFile >> r;) order.push_back(r);
    ASSERT_EQ(int(order.size()), n) << name;
    Image result(Image::Format::RGBA32F, whole.Width(), whole.Height());
    for (int r : order) {
      const Image brick = Image::ReadPng(dir + "/bricks/rank" + std::to_string(r) + "-" + name + ".png");
      for (unsigned y = 0; y < brick.Height(); ++y)
        for (unsigned x = 0; x < brick.Width(); ++x) {
          const Color front = brick.At(x, y);
          result.Set(x, y, front + result.At(x, y) * (1.0f - front.a));
        }
    }
    const test::ImageDiff d = test::Compare(result, whole);
    EXPECT_LE(d.max, 3.0 / 255) << name;  // each brick's PNG rounds once; the blend here is float
    EXPECT_LE(d.mean, 0.5 / 255) << name;
    // Every brick drew something, and none drew the whole volume.
    for (int r = 0; r < n; ++r)
      EXPECT_GT(test::Compare(Image::ReadPng(dir + "/bricks/rank" + std::to_string(r) + "-" + name + ".png"), whole).max,
                0.05)
          << "rank " << r << " " << name;
  }
}

INSTANTIATE_TEST_SUITE_P(RankCounts, SortLastBricks, ::testing::Values(2, 3, 4));

INSTANTIATE_TEST_SUITE_P(ChainAndTree, Replication, ::testing::Values("chain", "tree"),
                         [](const auto& info) { return std::string(info.param); });

// Pids whose command line contains every one of the given words.
std::vector<int> findProcesses(const std::vector<std::string>& words) {
  std::vector<int> pids;
  DIR* proc = opendir("/proc");
  while (dirent* e = readdir(proc)) {
    const int pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    std::string cmd = test::ReadFile("/proc/" + std::string(e->d_name) + "/cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    bool all = true;
    for (const auto& w : words) all = all && cmd.find(w) != std::string::npos;
    if (all) pids.push_back(pid);
  }
  closedir(proc);
  return pids;
}

// The file says 40x32 for every process; the master's --size wins
// everywhere: the slaves render at it and the display writes it.
TEST(Cluster, theMastersSizeIsTheSessionsFrameSize) {
  const std::string dir = test::TempDir("ClusterFrameSize");
  const std::string cfg = writeConfig(dir, "tree", true, true, "binaryswap");
  const std::string vol = writeVolume(dir);
  test::Process launch({test::Program("aura-launch"), "-n", "2", "--config", cfg, "--display", "--out",
                        dir + "/frames", "--", "aura-volume", "--volume", vol, "--tf", "grayscale", "--frames", "2",
                        "--size", "48x24"},
                       dir + "/launch.log");
  ASSERT_EQ(launch.Wait(90), 0) << launch.Log();
  EXPECT_EQ(launch.Log().find("warning"), std::string::npos) << launch.Log();
  for (const char* name : {"frame_0000.png", "frame_0001.png"}) {
    const Image frame = Image::ReadPng(dir + "/frames/" + name);
    EXPECT_EQ(frame.Width(), 48u) << name;
    EXPECT_EQ(frame.Height(), 24u) << name;
  }
}

TEST(Cluster, aSlaveKilledMidSessionIsReportedByTheMasterWithinSeconds) {
  const std::string dir = test::TempDir("ClusterSlaveDeath");
  const std::string cfg = writeConfig(dir, "tree");
  const std::string vol = writeVolume(dir);
  const std::vector<std::string> env = {"AURA_TOKEN=death-test", "LP_NUM_THREADS=1"};
  test::Process ars({test::Program("aura-ars"), "--config", cfg, "--expect", "4", "--port", "0"}, dir + "/ars.log", env);
  ASSERT_TRUE(ars.WaitForLog("listening on ", 10)) << ars.Log();
  std::smatch m;
  const std::string arsLog = ars.Log();
  ASSERT_TRUE(std::regex_search(arsLog, m, std::regex("listening on ([0-9.]+:[0-9]+)")));
  const std::string arsSet = "Server.ars=" + m[1].str();
  std::vector<std::unique_ptr<test::Process>> slaves;
  for (int r = 0; r < 4; ++r)
    slaves.push_back(std::make_unique<test::Process>(
        std::vector<std::string>{test::Program("aura-slave"), "--config", cfg, "--set", arsSet, "--rank-hint",
                                 std::to_string(r)},
        dir + "/slave" + std::to_string(r) + ".log", env));
  test::Process master({test::Program("aura-volume"), "--config", cfg, "--set", "Server.mode=remote", "--set", arsSet,
                        "--volume", vol, "--frames", "100000"},
                       dir + "/master.log", env);
  ASSERT_TRUE(slaves[0]->WaitForLog("session wired", 20)) << slaves[0]->Log() << master.Log();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // some frames in
  slaves[2]->Kill(SIGKILL);
  const auto killed = Clock::now();
  const int status = master.Wait(10);
  const double seconds = std::chrono::duration<double>(Clock::now() - killed).count();
  EXPECT_EQ(status, 1) << master.Log();
  EXPECT_LT(seconds, 6.0);
  const std::string log = master.Log();
  EXPECT_NE(log.find("aura-volume: error: "), std::string::npos) << log;
  EXPECT_NE(log.find("slave 2 failed in frame "), std::string::npos) << log;
  EXPECT_EQ(slaves[0]->Wait(5), 1) << slaves[0]->Log();
}

// A connection that never says a word, made to slave 0's port while the
// session is wired, once held slave 0's accept for its whole hello timeout,
// so the master was never accepted and the session failed.
TEST(Cluster, aSilentConnectionDuringWiringDoesNotKeepTheMasterOut) {
  const std::string dir = test::TempDir("ClusterSilentPeer");
  const std::string cfg = writeConfig(dir, "tree");
  const std::string vol = writeVolume(dir);
  const std::vector<std::string> env = {"AURA_TOKEN=silent-test", "LP_NUM_THREADS=1"};
  test::Process ars({test::Program("aura-ars"), "--config", cfg, "--expect", "2", "--port", "0"}, dir + "/ars.log", env);
  ASSERT_TRUE(ars.WaitForLog("listening on ", 10)) << ars.Log();
  std::smatch m;
  std::string log = ars.Log();
  ASSERT_TRUE(std::regex_search(log, m, std::regex("listening on ([0-9.]+:[0-9]+)")));
  const std::string arsSet = "Server.ars=" + m[1].str();
  std::vector<std::unique_ptr<test::Process>> slaves;
  for (int r = 0; r < 2; ++r)
    slaves.push_back(std::make_unique<test::Process>(
        std::vector<std::string>{test::Program("aura-slave"), "--config", cfg, "--set", arsSet, "--rank-hint",
                                 std::to_string(r)},
        dir + "/slave" + std::to_string(r) + ".log", env));
  ASSERT_TRUE(ars.WaitForLog("slave 0 registered: ", 20)) << ars.Log();
  log = ars.Log();
  ASSERT_TRUE(std::regex_search(log, m, std::regex("slave 0 registered: ([0-9.]+):([0-9]+)"))) << log;
  const int silent = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(silent, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(std::uint16_t(std::stoi(m[2].str())));
  ASSERT_EQ(::inet_pton(AF_INET, m[1].str().c_str(), &to.sin_addr), 1);
  ASSERT_EQ(::connect(silent, reinterpret_cast<const sockaddr*>(&to), sizeof to), 0);
  test::Process master({test::Program("aura-volume"), "--config", cfg, "--set", "Server.mode=remote", "--set", arsSet,
                        "--volume", vol, "--frames", "2"},
                       dir + "/master.log", env);
  EXPECT_EQ(master.Wait(30), 0) << master.Log() << slaves[0]->Log();
  for (auto& s : slaves) EXPECT_EQ(s->Wait(10), 0) << s->Log();
  ::close(silent);
}

// Sort-last in binary swap: a slave killed mid-session leaves its peers'
// frame unfinished, and the display server names the ranks that did not
// deliver once the frame is past Server timeoutMs, then stops with the master.
// With SortLast overlap="on" too, where the peers learn it on their
// compositing thread and report it at their next frame.
class SlaveKilledMidFrame : public ::testing::TestWithParam<bool> {};

TEST_P(SlaveKilledMidFrame, isReportedByTheDisplayServerAsMissing) {
  const bool overlap = GetParam();
  const std::string dir = test::TempDir(std::string("ClusterDisplayMissing") + (overlap ? "Overlap" : ""));
  const std::string cfg = writeConfig(dir, "tree", true, true, "binaryswap");
  const std::string vol = writeVolume(dir);
  const std::vector<std::string> env = {"AURA_TOKEN=missing-test", "LP_NUM_THREADS=1"};
  const std::vector<std::string> fast = {"--set", "Server.timeoutMs=1500"};
  const std::string overlapSet = std::string("SortLast.overlap=") + (overlap ? "on" : "off");
  auto address = [](const test::Process& p, const std::string& what) {
    std::smatch m;
    const std::string log = p.Log();
    EXPECT_TRUE(std::regex_search(log, m, std::regex("listening on ([0-9.]+:[0-9]+)"))) << log;
    return what + "=" + m[1].str();
  };
  test::Process ars({test::Program("aura-ars"), "--config", cfg, "--expect", "4", "--port", "0"}, dir + "/ars.log", env);
  test::Process display({test::Program("aura-display"), "--config", cfg, fast[0], fast[1], "--port", "0", "--out",
                         dir + "/frames"},
                        dir + "/display.log", env);
  ASSERT_TRUE(ars.WaitForLog("listening on ", 10)) << ars.Log();
  ASSERT_TRUE(display.WaitForLog("listening on ", 10)) << display.Log();
  const std::string arsSet = address(ars, "Server.ars"), displaySet = address(display, "Server.display");
  std::vector<std::unique_ptr<test::Process>> slaves;
  for (int r = 0; r < 4; ++r)
    slaves.push_back(std::make_unique<test::Process>(
        std::vector<std::string>{test::Program("aura-slave"), "--config", cfg, "--set", arsSet, "--set", displaySet,
                                 fast[0], fast[1], "--set", overlapSet, "--rank-hint", std::to_string(r)},
        dir + "/slave" + std::to_string(r) + ".log", env));
  test::Process master({test::Program("aura-volume"), "--config", cfg, "--set", "Server.mode=remote", "--set", arsSet,
                        "--set", displaySet, fast[0], fast[1], "--volume", vol, "--frames", "100000"},
                       dir + "/master.log", env);
  ASSERT_TRUE(slaves[0]->WaitForLog("session wired", 20)) << slaves[0]->Log() << master.Log();
  // Some frames in, so every rank has delivered.
  const auto started = Clock::now();
  while (!std::filesystem::exists(dir + "/frames/frame_0001.png") && test::Since(started).count() < 30000)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  slaves[2]->Kill(SIGKILL);
  const auto killed = Clock::now();
  // At once, when the connection drops: the rank and the frame it leaves
  // unfinished (its peers, which then fail, are named too, each on its line).
  const std::regex named("frame [0-9]+: rank 2 \\(.*\\) disconnected without a goodbye \\(.*\\); missing ranks ([0-9, ]+)");
  std::smatch m;
  std::string log;
  while (!std::regex_search(log = display.Log(), m, named) && test::Since(killed).count() < 5000)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_FALSE(m.empty()) << log;
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - killed).count(), 3.0);
  EXPECT_NE(m[1].str().find('2'), std::string::npos) << m[0];
  // The peers fail their frame too, and the master reports the failure and exits.
  EXPECT_EQ(master.Wait(10), 1) << master.Log();
  EXPECT_EQ(display.Wait(10), 0) << display.Log();
  // The peers end too, neither hung nor crashed: with their own failure (1)
  // or, when the master's goodbye comes first, cleanly (0).
  for (int r : {0, 1, 3}) {
    const int status = slaves[std::size_t(r)]->Wait(10);
    EXPECT_TRUE(status == 0 || status == 1) << "slave " << r << ": " << status << "\n" << slaves[std::size_t(r)]->Log();
  }
}

INSTANTIATE_TEST_SUITE_P(Overlap, SlaveKilledMidFrame, ::testing::Bool(),
                         [](const auto& info) { return std::string(info.param ? "on" : "off"); });

// A frozen slave (SIGSTOP) closes nothing: its peers time out on it and say
// so before they go, to the display and up the tree, so the display and the
// master name it, not only the ranks that then gave up.
TEST(Cluster, aFrozenSlaveIsNamedByTheDisplayServerAndTheMaster) {
  const std::string dir = test::TempDir("ClusterFrozenSlave");
  const std::string cfg = writeConfig(dir, "tree", true, true, "binaryswap");
  const std::string vol = writeVolume(dir);
  const std::vector<std::string> env = {"AURA_TOKEN=frozen-test", "LP_NUM_THREADS=1"};
  test::Process launch({test::Program("aura-launch"), "-n", "4", "--config", cfg, "--display", "--out",
                        dir + "/frames", "--set", "Server.timeoutMs=1500", "--", "aura-volume", "--volume", vol,
                        "--frames", "100000"},
                       dir + "/launch.log", env);
  const auto started = Clock::now();
  while (!std::filesystem::exists(dir + "/frames/frame_0001.png") && test::Since(started).count() < 30000)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto victims = findProcesses({"aura-slave", cfg, "--rank-hint 2"});
  ASSERT_EQ(victims.size(), 1u) << launch.Log();
  ::kill(victims[0], SIGSTOP);
  EXPECT_EQ(launch.Wait(20), 1) << launch.Log();
  const std::string log = launch.Log();
  // "rank 3: receive from rank 2 timed out after 1500 ms" from its compositing
  // partner, or "slave 2 failed in frame 5: ... (slave 2): silent for 1500 ms"
  // from its parent in the tree, whichever came first.
  // With heartbeats on the tree's links the parent names it by its silence.
  EXPECT_TRUE(std::regex_search(log, std::regex("\\[display\\] aura-display: .*peer reported an error: "
                                                ".*\\b(rank|slave) 2\\b.* (timed out after|silent for) 1500 ms")))
      << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("\\[master\\] aura-volume: error: .*\\b(rank|slave) 2\\b"))) << log;
  EXPECT_TRUE(findProcesses({cfg}).empty()) << "processes of the session survived";
}

// A frozen master (SIGSTOP) closes nothing either: its links carry
// heartbeats, so the display and rank 0 name it on their own connections
// after timeoutMs of silence, whatever the frames in flight take. The bound
// is the one promised (timeoutMs + 1 s), with a wide margin for the load.
TEST(Cluster, aFrozenMasterIsNamedByTheDisplayAndRankZeroOnTheirLinks) {
  const std::string dir = test::TempDir("ClusterFrozenMaster");
  const std::string cfg = writeConfig(dir, "tree", true, true, "binaryswap");
  const std::string vol = writeVolume(dir);
  test::Process launch({test::Program("aura-launch"), "-n", "4", "--config", cfg, "--display", "--out",
                        dir + "/frames", "--set", "Server.timeoutMs=1500", "--", "aura-volume", "--volume", vol,
                        "--frames", "100000"},
                       dir + "/launch.log", {"AURA_TOKEN=frozen-test", "LP_NUM_THREADS=1"});
  const auto started = Clock::now();
  while (!std::filesystem::exists(dir + "/frames/frame_0001.png") && test::Since(started).count() < 30000)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::vector<int> masters;
  for (int pid : findProcesses({"aura-volume", cfg}))  // not aura-launch, whose arguments name it too
    if (test::ReadFile("/proc/" + std::to_string(pid) + "/cmdline").find("aura-launch") == std::string::npos)
      masters.push_back(pid);
  ASSERT_EQ(masters.size(), 1u) << launch.Log();
  ::kill(masters[0], SIGSTOP);
  const auto frozen = Clock::now();
  const std::regex display("\\[display\\] aura-display: [0-9.:]+ \\(master\\): silent for 1500 ms; closing the session");
  while (!std::regex_search(launch.Log(), display) && test::Since(frozen).count() < 10000)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double named = std::chrono::duration<double>(Clock::now() - frozen).count();
  EXPECT_TRUE(std::regex_search(launch.Log(), display)) << launch.Log();
  EXPECT_LT(named, 1.5 + 1.0 + 3.0) << launch.Log();
  EXPECT_EQ(launch.Wait(20), 1) << launch.Log();
  EXPECT_TRUE(std::regex_search(launch.Log(), std::regex("\\[slave 0\\] aura-slave: .*\\(master\\): silent for 1500 ms")))
      << launch.Log();
  EXPECT_TRUE(findProcesses({cfg}).empty()) << "processes of the session survived";
}

TEST(Cluster, aSlaveKilledUnderTheLauncherIsReportedAndEverythingStops) {
  const std::string dir = test::TempDir("ClusterLaunchDeath");
  const std::string cfg = writeConfig(dir, "chain");
  const std::string vol = writeVolume(dir);
  test::Process launch({test::Program("aura-launch"), "-n", "3", "--config", cfg, "--", "aura-volume", "--volume", vol,
                        "--frames", "100000"},
                       dir + "/launch.log");
  ASSERT_TRUE(launch.WaitForLog("session wired", 20)) << launch.Log();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto victims = findProcesses({"aura-slave", cfg, "--rank-hint 1"});
  ASSERT_EQ(victims.size(), 1u);
  ::kill(victims[0], SIGKILL);
  const auto killed = Clock::now();
  EXPECT_EQ(launch.Wait(10), 1) << launch.Log();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - killed).count(), 6.0);
  EXPECT_NE(launch.Log().find("aura-launch: slave 1 killed by signal 9"), std::string::npos) << launch.Log();
  EXPECT_TRUE(findProcesses({cfg}).empty()) << "processes of the session survived";
}

}  // namespace
}  // namespace aura
