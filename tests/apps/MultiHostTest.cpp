// Sessions across hosts: the slaves on emulated cluster nodes (network
// namespaces with their own address and sshd, support/NetnsCluster.h), the
// ARS, the display server and the master on this machine, the head node.
// Started over ssh by aura-launch --host-file and by Open MPI's mpirun, in
// every sort-last mode, the display's frames must equal the frames one
// process renders alone (support/SortLastOracle.h); a host whose link goes
// down mid-session is reported by rank and everything exits. The commands are
// those of docs/launching.md. Skipped, with the reason, where namespaces
// cannot be built (not root, no CAP_NET_ADMIN, openssh or mpirun missing).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <thread>

#include "support/NetnsCluster.h"
#include "support/SortLastOracle.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

const std::string kBin = std::string(AURA_BINARY_DIR) + "/apps";
constexpr const char* kToken = "AURA_TOKEN=multihost-token";

test::OracleScene sceneFor(const std::string& mode, const std::string& dir, const std::string& framebuffer) {
  if (mode == "stencil") return test::WriteStencilScene(dir);
  test::VolumeOracle o;
  o.mode = mode;
  o.framebuffer = framebuffer;
  return test::WriteVolumeScene(dir, o);
}

// An MPI host file (aura-launch reads the same syntax): host i gets slots[i].
std::string writeHostFile(const std::string& dir, const test::NetnsCluster& cluster, std::vector<int> slots) {
  std::ofstream out(dir + "/hosts");
  for (std::size_t i = 0; i < slots.size(); ++i) out << cluster.Hosts()[i] << " slots=" << slots[i] << "\n";
  return dir + "/hosts";
}

std::vector<std::string> hostFileLaunch(const test::OracleScene& scene, const test::NetnsCluster& cluster,
                                        const std::string& hosts, const std::string& out) {
  std::vector<std::string> launch = {test::Program("aura-launch"), "--host-file", hosts, "--ars-host", cluster.Head(),
                                     "--bin-dir", kBin, "--config", scene.config, "--display", "--out", out, "--"};
  launch.insert(launch.end(), scene.app.begin(), scene.app.end());
  return launch;
}

class MultiHost : public ::testing::TestWithParam<std::string> {
 protected:
  void build(std::vector<std::string> programs = {}) {
    if (const std::string why = test::NetnsCluster::Unavailable(programs); !why.empty())
      GTEST_SKIP() << "no emulated hosts: " << why;
    cluster_ = std::make_unique<test::NetnsCluster>(2);
  }
  std::unique_ptr<test::NetnsCluster> cluster_;
};

using MultiHostSsh = MultiHost;

// Three slaves, two on host 1 and one on host 2, started over ssh.
TEST_P(MultiHostSsh, aHostFileSessionOnTwoHostsEqualsOneProcess) {
  ASSERT_NO_FATAL_FAILURE(build());
  if (IsSkipped()) return;
  const test::OracleScene scene = sceneFor(GetParam(), test::TempDir("MultiHostSsh-" + GetParam()), "rgba8");
  ASSERT_NO_FATAL_FAILURE(test::RenderReference(scene));
  const std::string hosts = writeHostFile(scene.dir, *cluster_, {2, 1});
  test::Process run(hostFileLaunch(scene, *cluster_, hosts, scene.dir + "/hosts-out"), scene.dir + "/launch.log",
                    {cluster_->PathWithSsh(), kToken});
  ASSERT_EQ(run.Wait(120), 0) << run.Log();
  const std::string log = run.Log();
  for (const std::string& slave : {"slave 0 registered: " + cluster_->Hosts()[0] + ":",
                                   "slave 2 registered: " + cluster_->Hosts()[1] + ":"})
    EXPECT_NE(log.find(slave), std::string::npos) << slave << "\nin:\n" << log;
  test::ExpectMatchesReference(scene, scene.dir + "/hosts-out");
}

INSTANTIATE_TEST_SUITE_P(EveryMode, MultiHostSsh,
                         ::testing::Values("normal", "binaryswap", "directsend", "pipeline", "stencil"));

using MultiHostMpirun = MultiHost;

// Four slaves, two per host, started by Open MPI over ssh; the ARS and the
// display on fixed ports of the head's address, as docs/launching.md does.
// A mode with "+mpi" also composites over MPI (SortLast transport="mpi"),
// which then crosses the hosts' links.
TEST_P(MultiHostMpirun, slavesStartedByMpirunOnTwoHostsEqualOneProcess) {
  ASSERT_NO_FATAL_FAILURE(build({"mpirun"}));
  if (IsSkipped()) return;
  const std::string mode = GetParam().substr(0, GetParam().find('+'));
  const bool mpi = mode != GetParam();
  if (mpi && !AURA_WITH_MPI) GTEST_SKIP() << "built without MPI (AURA_WITH_MPI=OFF)";
  const test::OracleScene scene =
      sceneFor(mode, test::TempDir("MultiHostMpirun-" + mode + (mpi ? "-mpi" : "")), "rgba32f");
  ASSERT_NO_FATAL_FAILURE(test::RenderReference(scene));
  const std::string hosts = writeHostFile(scene.dir, *cluster_, {2, 2});
  const std::string head = cluster_->Head();
  const std::string ars = "Server.ars=" + head + ":7700", display = "Server.display=" + head + ":7701";
  const std::vector<std::string> env = {kToken};

  test::Process arsProcess({kBin + "/aura-ars", "--config", scene.config, "--expect", "4", "--port", "7700", "--set",
                            "Server.bind=" + head},
                           scene.dir + "/ars.log", env);
  test::Process displayProcess({kBin + "/aura-display", "--config", scene.config, "--expect", "4", "--port", "7701",
                                "--set", "Server.bind=" + head, "--out", scene.dir + "/mpirun-out"},
                               scene.dir + "/display.log", env);
  ASSERT_TRUE(arsProcess.WaitForLog("aura-ars: listening on", 10)) << arsProcess.Log();
  ASSERT_TRUE(displayProcess.WaitForLog("aura-display: listening on", 10)) << displayProcess.Log();
  test::Process mpirun({"/usr/bin/env", "mpirun", "--allow-run-as-root", "-np", "4", "--hostfile", hosts, "--mca",
                        "plm_rsh_agent", cluster_->Ssh(), "-x", "AURA_TOKEN", "-x", "LP_NUM_THREADS=1",
                        kBin + "/aura-slave", "--config", scene.config, "--set", ars, "--set", display, "--set",
                        "Server.bind=0.0.0.0", "--set", std::string("SortLast.transport=") + (mpi ? "mpi" : "tcp")},
                       scene.dir + "/mpirun.log", env);
  std::vector<std::string> master = scene.app;
  master[0] = kBin + "/" + master[0];
  master.insert(master.begin() + 1, {"--config", scene.config, "--set", "Server.mode=remote", "--set", ars, "--set",
                                     display});
  test::Process masterProcess(master, scene.dir + "/master.log", env);

  ASSERT_EQ(masterProcess.Wait(120), 0) << masterProcess.Log() << mpirun.Log() << arsProcess.Log();
  ASSERT_EQ(mpirun.Wait(30), 0) << mpirun.Log();
  ASSERT_EQ(displayProcess.Wait(30), 0) << displayProcess.Log();
  arsProcess.Kill(SIGTERM);
  EXPECT_EQ(arsProcess.Wait(10), 0) << arsProcess.Log();
  // The ranks are Open MPI's: 0 and 1 on host 1, 2 and 3 on host 2.
  const std::string log = arsProcess.Log();
  for (int r = 0; r < 4; ++r) {
    const std::string slave = "slave " + std::to_string(r) + " registered: " + cluster_->Hosts()[r / 2] + ":";
    EXPECT_NE(log.find(slave), std::string::npos) << slave << "\nin:\n" << log;
  }
  test::ExpectMatchesReference(scene, scene.dir + "/mpirun-out");
}

INSTANTIATE_TEST_SUITE_P(EveryMode, MultiHostMpirun,
                         ::testing::Values("normal", "binaryswap", "directsend", "pipeline", "stencil"));
INSTANTIATE_TEST_SUITE_P(MpiTransport, MultiHostMpirun,
                         ::testing::Values("normal+mpi", "binaryswap+mpi", "directsend+mpi", "pipeline+mpi"));

// Host 2 (ranks 2 and 3) loses its link while frames flow: a slave on host 1
// names the rank it lost within timeoutMs + 1 s, aura-launch fails, and no
// slave is left on either host.
TEST_F(MultiHost, aHostWhoseLinkGoesDownIsReportedByRankAndEverythingExits) {
  ASSERT_NO_FATAL_FAILURE(build());
  if (IsSkipped()) return;
  // Also the master's wait for the session: four slaves over ssh on a loaded
  // two-core machine need a few seconds to register.
  constexpr int kTimeoutMs = 4000;
  test::OracleScene scene = sceneFor("binaryswap", test::TempDir("MultiHostLinkDown"), "rgba8");
  const auto frames = std::find(scene.app.begin(), scene.app.end(), "--frames");
  *(frames + 1) = "100000";  // longer than the test
  const std::string hosts = writeHostFile(scene.dir, *cluster_, {2, 2});
  std::vector<std::string> launch = hostFileLaunch(scene, *cluster_, hosts, scene.dir + "/out");
  launch.insert(launch.begin() + 1, {"--set", "Server.timeoutMs=" + std::to_string(kTimeoutMs)});
  test::Process run(launch, scene.dir + "/launch.log", {cluster_->PathWithSsh(), kToken});

  const auto framesFlow = Clock::now() + std::chrono::seconds(60);
  while (!std::filesystem::exists(scene.dir + "/out/frame_0005.png") && Clock::now() < framesFlow &&
         run.Wait(0.02) < 0) {
  }
  ASSERT_TRUE(std::filesystem::exists(scene.dir + "/out/frame_0005.png")) << run.Log();
  ASSERT_EQ(cluster_->Exec(2, "ip link set eth0 down").status, 0);
  const auto down = Clock::now();

  const std::regex report("(receive from rank [23] (timed out|failed)|send to rank [23]:|slave [23] failed in frame)");
  while (!std::regex_search(run.Log(), report) && test::Since(down) < milliseconds(kTimeoutMs + 3000))
    std::this_thread::sleep_for(milliseconds(20));
  const auto reported = test::Since(down);
  EXPECT_TRUE(std::regex_search(run.Log(), report)) << run.Log();
  EXPECT_LE(reported.count(), kTimeoutMs + 1000) << run.Log();
  EXPECT_EQ(run.Wait(10), 1) << run.Log();
  // The slaves on host 2 time out too, on their own: nothing reaches them.
  const auto gone = [&] { return cluster_->Count(1, "aura-slave") + cluster_->Count(2, "aura-slave") == 0; };
  while (!gone() && test::Since(down) < milliseconds(2 * kTimeoutMs + 3000)) std::this_thread::sleep_for(milliseconds(50));
  EXPECT_TRUE(gone()) << cluster_->Count(1, "aura-slave") << " slaves left on host 1, "
                      << cluster_->Count(2, "aura-slave") << " on host 2";
}

}  // namespace
}  // namespace aura
