#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include "launch/Launcher.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

namespace fs = std::filesystem;

using Result = test::CommandResult;

const std::string kLauncher = std::string(AURA_BINARY_DIR) + "/apps/aura-launch";
const std::string kConfig = std::string(AURA_SOURCE_DIR) + "/config/aura.cfg";

// env is a prefix of environment changes for env(1), e.g. "-u LP_NUM_THREADS AURA_TOKEN=x".
Result run(const std::string& env, const std::string& args) {
  return test::RunCommand("env " + env + " " + kLauncher + " " + args + " 2>&1");
}

void writeScript(const std::string& path, const std::string& body) {
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(path, fs::perms::owner_all);
}

// A bin dir with fake aura-ars, aura-slave, aura-display and a master, so the
// launcher runs for real without the cluster programs.
class AuraLaunch : public ::testing::Test {
 protected:
  void SetUp() override {
    bin_ = test::TempDir(std::string("AuraLaunch_") +
                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    writeScript(bin_ + "/aura-ars", "echo 'aura-ars: listening on 127.0.0.1:40123'; exec sleep 30");
    writeScript(bin_ + "/aura-slave", "echo \"slave $*\"; touch " + bin_ + "/up.$$; exec sleep 30");
    writeScript(bin_ + "/aura-display", "echo 'aura-display: listening on 127.0.0.1:40124'; echo \"display $*\"; touch " +
                                            bin_ + "/up.$$; exec sleep 30");
    // The master starts after everything else; it waits until the others have spoken.
    master_ = bin_ + "/master";
    writeScript(master_, "while [ $(ls " + bin_ + " | grep -c '^up') -lt $UP ]; do sleep 0.02; done\n"
                         "echo \"master $*\"; exit ${STATUS:-0}");
  }
  std::string bin_;
  std::string master_;
};

TEST_F(AuraLaunch, dryRunPrintsEveryCommandWithItsEnvironment) {
  const Result r = run("-u LP_NUM_THREADS AURA_TOKEN=tok",
                       "-n 2 --config " + kConfig + " --bin-dir " + bin_ + " --dry-run -- master --frames 2");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string threads = std::to_string(std::max(1u, AvailableCores()));
  const std::string ars = "'Server.ars=127.0.0.1:<ars-port>'";
  EXPECT_EQ(r.output,
            "AURA_TOKEN=tok " + bin_ + "/aura-ars --config " + kConfig + " --expect 2 --port 0\n"
            "AURA_TOKEN=tok LP_NUM_THREADS=" + threads + " " + bin_ + "/aura-slave --config " + kConfig +
            " --set " + ars + " --rank-hint 0\n"
            "AURA_TOKEN=tok LP_NUM_THREADS=" + threads + " " + bin_ + "/aura-slave --config " + kConfig +
            " --set " + ars + " --rank-hint 1\n"
            "AURA_TOKEN=tok " + master_ + " --config " + kConfig + " --set Server.mode=remote --set " + ars +
            " --frames 2\n");
}

TEST_F(AuraLaunch, dryRunWithHostFileShowsTheSshCommands) {
  std::ofstream(bin_ + "/hosts") << "# two nodes\nnode1 slots=2\nnode2\n";
  const Result r = run("LP_NUM_THREADS=4 AURA_TOKEN=tok",
                       "--host-file " + bin_ + "/hosts --ars-host head --ars-port 7700 --display --config " + kConfig +
                           " --bin-dir " + bin_ + " --dry-run -- master");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string remote = "ssh -o BatchMode=yes node1 IFS= read -r AURA_TOKEN '&&' export AURA_TOKEN '&&' exec env LP_NUM_THREADS=4 " + bin_ +
                             "/aura-slave --config " + kConfig +
                             " --set Server.ars=head:7700 --set Server.bind=0.0.0.0 --rank-hint ";
  const std::string display = " --set \"'Server.display=head:<display-port>'\"";
  EXPECT_EQ(r.output,
            "AURA_TOKEN=tok " + bin_ + "/aura-ars --config " + kConfig +
                " --expect 3 --port 7700 --set Server.bind=0.0.0.0\n"
                "AURA_TOKEN=tok " + bin_ + "/aura-display --config " + kConfig +
                " --port 0 --expect 3 --set Server.bind=0.0.0.0\n" +
                remote + "0" + display + "\n" + remote + "1" + display + "\n" +
                "ssh -o BatchMode=yes node2 IFS= read -r AURA_TOKEN '&&' export AURA_TOKEN '&&' exec env LP_NUM_THREADS=4 " + bin_ + "/aura-slave --config " +
                kConfig + " --set Server.ars=head:7700 --set Server.bind=0.0.0.0 --rank-hint 2" + display + "\n"
                "AURA_TOKEN=tok " + master_ + " --config " + kConfig +
                " --set Server.mode=remote --set Server.ars=127.0.0.1:7700 --set 'Server.display=127.0.0.1:<display-port>'\n");
}

TEST_F(AuraLaunch, withoutAuraTokenEveryProcessGetsTheSameRandomOne) {
  const Result r = run("-u AURA_TOKEN", "-n 1 --config " + kConfig + " --bin-dir " + bin_ + " --dry-run -- master");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::regex token("AURA_TOKEN=([0-9a-f]{32}) ");
  std::vector<std::string> tokens;
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), token); it != std::sregex_iterator(); ++it)
    tokens.push_back((*it)[1]);
  ASSERT_EQ(tokens.size(), 3u) << r.output;
  EXPECT_EQ(tokens[0], tokens[1]);
  EXPECT_EQ(tokens[0], tokens[2]);
}

TEST_F(AuraLaunch, bareProgramsAreLookedUpNextToAuraLaunchBeforePath) {
  writeScript(bin_ + "/aura-launch", "exit 0");
  const Result r = run("AURA_TOKEN=tok PATH=" + bin_ + ":/usr/bin:/bin",
                       "-n 1 --config " + kConfig + " --dry-run -- aura-launch");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\nAURA_TOKEN=tok " + std::string(AURA_BINARY_DIR) + "/apps/aura-launch --config "),
            std::string::npos)
      << r.output;
}

TEST_F(AuraLaunch, missingProgramIsAnErrorNamingWhereItLooked) {
  fs::remove(bin_ + "/aura-slave");
  const Result r = run("PATH=/nonexistent", "-n 2 --config " + kConfig + " --bin-dir " + bin_ + " -- master");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "aura-launch: error: cannot find aura-slave (looked in " + bin_ + " and PATH)\n");
}

TEST_F(AuraLaunch, missingMasterCommandAndBadSlaveCountAreErrors) {
  Result r = run("", "-n 2 --config " + kConfig + " --bin-dir " + bin_);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "aura-launch: error: no master command after --\n");
  r = run("", "-n 2 --config " + kConfig + " --bin-dir " + bin_ + " --");
  EXPECT_EQ(r.output, "aura-launch: error: no master command after --\n");
  r = run("", "-n 0 --config " + kConfig + " --bin-dir " + bin_ + " -- master");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "aura-launch: error: -n must be at least 1 (got 0)\n");
}

TEST_F(AuraLaunch, badHostFileNamesFileAndLine) {
  std::ofstream(bin_ + "/hosts") << "node1\nnode2 slots=two\n";
  const Result r = run("", "--host-file " + bin_ + "/hosts --config " + kConfig + " --bin-dir " + bin_ +
                               " --dry-run -- master");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "aura-launch: error: " + bin_ + "/hosts:2: bad slots value \"two\" (expected a positive integer)\n");
}

TEST_F(AuraLaunch, badConfigIsReportedOnceBeforeAnythingStarts) {
  std::ofstream(bin_ + "/bad.cfg") << "<Aura>\n  <Server mode=\"sideways\"/>\n</Aura>\n";
  const Result r = run("", "-n 1 --config " + bin_ + "/bad.cfg --bin-dir " + bin_ + " -- master");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output.rfind("aura-launch: error: " + bin_ + "/bad.cfg:2: Server.mode", 0), 0u) << r.output;
  EXPECT_EQ(r.output.find("[ars]"), std::string::npos) << r.output;
}

TEST_F(AuraLaunch, aWrongArsHostIsReportedBeforeAnythingStarts) {
  std::ofstream(bin_ + "/hosts") << "node1\n";
  const Result r = run("", "--host-file " + bin_ + "/hosts --ars-host 198.51.100.7 --config " + kConfig +
                               " --bin-dir " + bin_ + " -- master");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output,
            "aura-launch: error: --ars-host 198.51.100.7 is not an address of this machine; the remote slaves reach the ARS "
            "and the display there (give --ars-host this machine's address on the slaves' network)\n");
}

TEST_F(AuraLaunch, helpDocumentsEveryOption) {
  const Result r = run("", "--help");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* opt : {"-n,--slaves", "--config", "--display", "--ars-port", "--ars-host", "--host-file",
                          "--bin-dir", "--dry-run", "--timeout-s", "Everything after --", "AURA_TOKEN",
                          "LP_NUM_THREADS", "EXIT STATUS"})
    EXPECT_NE(r.output.find(opt), std::string::npos) << opt;
}

TEST_F(AuraLaunch, runsTheProcessesAndForwardsTheirOutputWithPrefixes) {
  const Result r = run("UP=3 AURA_TOKEN=tok", "-n 2 --display --config " + kConfig + " --bin-dir " + bin_ +
                                                  " -- master --frames 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string ars = " --set Server.ars=127.0.0.1:40123";
  for (const std::string& line :
       {std::string("[ars] aura-ars: listening on 127.0.0.1:40123\n"),
        std::string("[display] aura-display: listening on 127.0.0.1:40124\n"),
        "[display] display --config " + kConfig + " --port 0 --expect 2\n",
        "[slave 0] slave --config " + kConfig + ars + " --rank-hint 0 --set Server.display=127.0.0.1:40124\n",
        "[slave 1] slave --config " + kConfig + ars + " --rank-hint 1 --set Server.display=127.0.0.1:40124\n",
        "[master] master --config " + kConfig + " --set Server.mode=remote" + ars +
            " --set Server.display=127.0.0.1:40124 --frames 1\n"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\nin:\n" << r.output;
  EXPECT_EQ(r.output.find("aura-launch:"), std::string::npos) << r.output;
}

TEST_F(AuraLaunch, failingMasterGivesItsStatus) {
  // The fake slave stays: a short Server.timeoutMs bounds the wait for it to leave.
  const Result r = run("UP=1 STATUS=4", "-n 1 --config " + kConfig + " --set Server.timeoutMs=500 --bin-dir " + bin_ +
                                            " -- master");
  EXPECT_EQ(r.status, 4);
  EXPECT_NE(r.output.find("aura-launch: master exited with status 4\n"), std::string::npos) << r.output;
}

TEST_F(AuraLaunch, slaveDyingStopsTheRunWithinSeconds) {
  writeScript(bin_ + "/aura-slave", "[ \"$8\" = 1 ] && exit 1; exec sleep 30");
  const auto start = std::chrono::steady_clock::now();
  // The master (which never exits here) gets Server.timeoutMs + 1 s to name
  // the failure, then everything is stopped.
  const Result r = run("UP=99", "-n 2 --config " + kConfig + " --set Server.timeoutMs=500 --bin-dir " + bin_ +
                                    " -- master");
  EXPECT_EQ(r.status, 1);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_NE(r.output.find("aura-launch: slave 1 exited with status 1\n"), std::string::npos) << r.output;
}

TEST_F(AuraLaunch, silentArsTimesOut) {
  writeScript(bin_ + "/aura-ars", "exec sleep 30");
  const Result r = run("", "-n 1 --timeout-s 0.5 --config " + kConfig + " --bin-dir " + bin_ + " -- master");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "aura-launch: ars did not report its port within 0.5 s\n");
}

TEST_F(AuraLaunch, sigintToTheLauncherStopsTheRunWith130) {
  // The master's parent is aura-launch.
  writeScript(master_, "kill -INT $PPID; exec sleep 30");
  const Result r = run("", "-n 1 --config " + kConfig + " --bin-dir " + bin_ + " -- master");
  EXPECT_EQ(r.status, 130);
  EXPECT_NE(r.output.find("aura-launch: received SIGINT, stopping\n"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace aura
