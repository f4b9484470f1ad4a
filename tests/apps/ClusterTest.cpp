// The cluster runtime end to end, with real processes on loopback: ARS,
// slaves and the master (aura-volume in remote mode).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <dirent.h>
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

std::string writeConfig(const std::string& dir, const std::string& forward) {
  std::ofstream cfg(dir + "/aura.cfg");
  cfg << "<Aura>\n"
         "  <Display width=\"40\" height=\"32\"/>\n"
         "  <Server timeoutMs=\"4000\" forward=\"" << forward << "\"/>\n"
         "  <Renderer slices=\"48\"/>\n"
         "  <Viewport type=\"remote\"><Processor name=\"transmit\" verify=\"on\"/></Viewport>\n"
         "  <Viewport type=\"slave\"><Processor name=\"receive\"/><Processor name=\"forward\"/>"
         "<Processor name=\"opengl\"/></Viewport>\n"
         "</Aura>\n";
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
