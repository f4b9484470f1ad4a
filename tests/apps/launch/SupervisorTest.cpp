#include "launch/Supervisor.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "launch/LaunchPlan.h"
#include "support/LaunchSupport.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using test::secondsSince;
using test::writeScript;

// Small shell scripts as children.
ProcessSpec service(const std::string& label, const std::string& program) {
  return {label, {program}, {}, "", false};
}
ProcessSpec master(const std::string& program) { return {"master", {program}, {}, "", true}; }

// Alive and not a zombie (a reparented grandchild may wait a while for init).
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return false;
  const auto paren = text.rfind(')');
  return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] != 'Z';
}

// Killing is asynchronous, and a grandchild cannot be waited for: give it a moment.
bool diesSoon(pid_t pid) {
  for (int i = 0; i < 100 && alive(pid); ++i) ::usleep(20000);
  return !alive(pid);
}

pid_t readPid(const std::string& file) {
  pid_t pid = 0;
  for (int i = 0; i < 100 && pid == 0; ++i) {
    std::ifstream(file) >> pid;
    if (pid == 0) ::usleep(20000);
  }
  return pid;
}

TEST(LaunchSupervisor, waitsAreGivenInSeconds) {
  EXPECT_EQ(SecondsText(milliseconds(400)), "0.4");
  EXPECT_EQ(SecondsText(milliseconds(10000)), "10");
  EXPECT_EQ(SecondsText(milliseconds(2500)), "2.5");
}

TEST(LaunchSupervisor, forwardsLinesWithTheLabelAndFlushesPartialLines) {
  const std::string dir = test::TempDir("SupervisorPrefix");
  const auto svc = writeScript(dir, "svc", "echo one; echo two >&2; printf partial; touch " + dir +
                                               "/ready; exec sleep 30");
  const auto m =
      writeScript(dir, "m", "while [ ! -e " + dir + "/ready ]; do sleep 0.02; done; echo done; echo bye >&2");
  std::ostringstream out, err;
  int result = -1;
  {
    Supervisor sup(out, err, milliseconds(2000));
    sup.Start(service("slave 0", svc));
    sup.Start(master(m));
    result = sup.Run();
  }
  EXPECT_EQ(result, 0);
  EXPECT_NE(out.str().find("[slave 0] one\n"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("[slave 0] partial\n"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("[master] done\n"), std::string::npos) << out.str();
  EXPECT_NE(err.str().find("[slave 0] two\n"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("[master] bye\n"), std::string::npos) << err.str();
  EXPECT_EQ(out.str().find("aura-launch:"), std::string::npos) << out.str();
}

TEST(LaunchSupervisor, masterExitZeroTerminatesServicesAndTheirChildren) {
  const std::string dir = test::TempDir("SupervisorMasterZero");
  const auto svc = writeScript(dir, "svc", "sleep 30 & echo $! > " + dir + "/grandchild; wait");
  const auto sleeper = writeScript(dir, "sleeper", "exec sleep 30");
  const auto m = writeScript(dir, "m", "while [ ! -s " + dir + "/grandchild ]; do sleep 0.02; done; exit 0");
  std::ostringstream out, err;
  const auto start = Clock::now();
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(service("ars", sleeper));
  sup.Start(service("slave 0", svc));
  sup.Start(master(m));
  EXPECT_EQ(sup.Run(), 0);
  EXPECT_LT(secondsSince(start), 1.9);  // SIGTERM sufficed, no grace period wait
  const pid_t grandchild = readPid(dir + "/grandchild");
  ASSERT_GT(grandchild, 0);
  EXPECT_TRUE(diesSoon(grandchild));
  EXPECT_EQ(err.str(), "");
}

TEST(LaunchSupervisor, serviceExitingWithOneIsReportedAndStopsTheOthers) {
  const std::string dir = test::TempDir("SupervisorServiceFails");
  const auto sleeper = writeScript(dir, "sleeper", "echo $$ >> " + dir + "/pids; exec sleep 30");
  const auto failing = writeScript(dir, "failing", "sleep 0.3; echo 'cannot register' >&2; exit 1");
  std::ostringstream out, err;
  const auto start = Clock::now();
  int result = -1;
  {
    Supervisor sup(out, err, milliseconds(2000));
    sup.Start(service("ars", sleeper));
    sup.Start(service("slave 0", sleeper));
    sup.Start(service("slave 1", failing));
    sup.Start(master(sleeper));
    result = sup.Run();
  }
  EXPECT_EQ(result, 1);
  EXPECT_LT(secondsSince(start), 3.0);
  EXPECT_NE(err.str().find("[slave 1] cannot register\naura-launch: slave 1 exited with status 1\n"),
            std::string::npos)
      << err.str();
  std::ifstream pids(dir + "/pids");
  int count = 0;
  for (pid_t pid; pids >> pid; ++count) EXPECT_TRUE(diesSoon(pid)) << pid;
  EXPECT_EQ(count, 3);
}

// The master's waits are bounded: given the time, it names the failure it
// saw in its last words before everything is stopped; so do the slaves when
// the master fails.
TEST(LaunchSupervisor, afterAServiceFailsTheOthersMayExitOnTheirOwnAndTheirLastLinesAreKept) {
  const std::string dir = test::TempDir("SupervisorMasterWait");
  const auto sleeper = writeScript(dir, "sleeper", "exec sleep 30");
  const auto failing = writeScript(dir, "failing", "sleep 0.2; exit 1");
  // Exits 1 some time after the service failed, as a master whose wait ended.
  const auto m = writeScript(dir, "m", "sleep 0.6; echo 'aura-volume: error: slave 1 failed in frame 3' >&2; exit 1");
  std::ostringstream out, err;
  int result = -1;
  {
    Supervisor sup(out, err, milliseconds(2000));
    sup.SetFailureWait(milliseconds(5000));
    sup.Start(service("ars", sleeper));
    sup.Start(service("slave 1", failing));
    sup.Start(master(m));
    result = sup.Run();
  }
  EXPECT_EQ(result, 1);
  EXPECT_NE(err.str().find("aura-launch: slave 1 exited with status 1\n"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("[master] aura-volume: error: slave 1 failed in frame 3\n"), std::string::npos)
      << err.str();
  EXPECT_EQ(err.str().find("master exited"), std::string::npos) << err.str();  // the root cause stays named
}

TEST(LaunchSupervisor, aMasterThatDoesNotExitAfterAServiceFailedIsStoppedAfterTheFailureWait) {
  const std::string dir = test::TempDir("SupervisorMasterWaitEnds");
  const auto sleeper = writeScript(dir, "sleeper", "echo $$ >> " + dir + "/pids; exec sleep 30");
  const auto failing = writeScript(dir, "failing", "sleep 0.2; exit 1");
  std::ostringstream out, err;
  const auto start = Clock::now();
  int result = -1;
  {
    Supervisor sup(out, err, milliseconds(2000));
    sup.SetFailureWait(milliseconds(500));
    sup.Start(service("slave 0", failing));
    sup.Start(master(sleeper));
    result = sup.Run();
  }
  EXPECT_EQ(result, 1);
  EXPECT_GE(secondsSince(start), 0.7);  // 0.2 s, then the whole failure wait
  EXPECT_LT(secondsSince(start), 3.0);
  std::ifstream pids(dir + "/pids");
  pid_t pid = 0;
  ASSERT_TRUE(pids >> pid);
  EXPECT_TRUE(diesSoon(pid)) << pid;
}

TEST(LaunchSupervisor, afterTheMasterFailsTheSlavesMayExitOnTheirOwnButTheArsIsNotWaitedFor) {
  const std::string dir = test::TempDir("SupervisorFailureWaitMaster");
  const auto ars = writeScript(dir, "ars", "exec sleep 30");
  // Well after the master: its exit is then the root cause the launcher names.
  const auto slave = writeScript(dir, "slave", "sleep 1.5; echo 'slave 1: error: (master): receive timed out' >&2; exit 1");
  const auto m = writeScript(dir, "m", "sleep 0.1; exit 3");
  std::ostringstream out, err;
  const auto start = Clock::now();
  int result = -1;
  {
    Supervisor sup(out, err, milliseconds(2000));
    sup.SetFailureWait(milliseconds(5000));
    sup.Start(service("ars", ars));
    sup.Start(service("slave 1", slave));
    sup.Start(master(m));
    result = sup.Run();
  }
  EXPECT_EQ(result, 3);
  EXPECT_LT(secondsSince(start), 4.0);  // not the whole 5 s wait: the ARS is stopped, not waited for
  EXPECT_NE(err.str().find("aura-launch: master exited with status 3\n"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("[slave 1] slave 1: error: (master): receive timed out\n"), std::string::npos) << err.str();
}

TEST(LaunchSupervisor, serviceKilledBySignalIsReportedWithTheSignal) {
  const std::string dir = test::TempDir("SupervisorKilled");
  const auto killed = writeScript(dir, "killed", "sleep 0.2; kill -9 $$");
  const auto m = writeScript(dir, "m", "exec sleep 30");
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(service("slave 2", killed));
  sup.Start(master(m));
  EXPECT_EQ(sup.Run(), 1);
  EXPECT_EQ(err.str(), "aura-launch: slave 2 killed by signal 9\n");
}

TEST(LaunchSupervisor, serviceFinishingWithZeroBeforeTheMasterIsNoFailure) {
  const std::string dir = test::TempDir("SupervisorServiceZero");
  const auto quits = writeScript(dir, "quits", "exit 0");
  const auto m = writeScript(dir, "m", "sleep 0.5; exit 0");
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(service("slave 1", quits));
  sup.Start(master(m));
  EXPECT_EQ(sup.Run(), 0);
  EXPECT_EQ(err.str(), "");
}

TEST(LaunchSupervisor, failingMasterGivesItsStatus) {
  const std::string dir = test::TempDir("SupervisorMasterFails");
  const auto svc = writeScript(dir, "svc", "exec sleep 30");
  const auto m = writeScript(dir, "m", "exit 3");
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(service("ars", svc));
  sup.Start(master(m));
  EXPECT_EQ(sup.Run(), 3);
  EXPECT_EQ(err.str(), "aura-launch: master exited with status 3\n");
}

TEST(LaunchSupervisor, serviceIgnoringSigtermGetsSigkillAfterTheGracePeriod) {
  const std::string dir = test::TempDir("SupervisorIgnoresTerm");
  const auto stubborn = writeScript(dir, "stubborn", "trap '' TERM; echo $$ > " + dir +
                                                         "/pid; while true; do sleep 0.05; done");
  const auto m = writeScript(dir, "m", "while [ ! -s " + dir + "/pid ]; do sleep 0.02; done; exit 0");
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(400));
  sup.Start(service("slave 0", stubborn));
  sup.Start(master(m));
  const auto start = Clock::now();
  EXPECT_EQ(sup.Run(), 0);
  const double took = secondsSince(start);
  EXPECT_GE(took, 0.4);
  EXPECT_LT(took, 3.0);
  EXPECT_EQ(err.str(), "aura-launch: slave 0 did not stop within 0.4 s after SIGTERM; sending SIGKILL\n");
  EXPECT_TRUE(diesSoon(readPid(dir + "/pid")));
}

TEST(LaunchSupervisor, sigintToTheLauncherStopsEveryone) {
  const std::string dir = test::TempDir("SupervisorSigint");
  const auto svc = writeScript(dir, "svc", "echo $$ >> " + dir + "/pids; exec sleep 30");
  // $PPID of the child is this test process, the launcher.
  const auto m = writeScript(dir, "m", "echo $$ >> " + dir + "/pids; sleep 0.2; kill -INT $PPID; exec sleep 30");
  std::ostringstream out, err;
  const auto start = Clock::now();
  int result = -1;
  {
    Supervisor sup(out, err, milliseconds(2000));
    sup.Start(service("ars", svc));
    sup.Start(service("slave 0", svc));
    sup.Start(master(m));
    result = sup.Run();
  }
  EXPECT_EQ(result, 130);
  EXPECT_LT(secondsSince(start), 3.0);
  EXPECT_EQ(err.str(), "aura-launch: received SIGINT, stopping\n");
  std::ifstream pids(dir + "/pids");
  int count = 0;
  for (pid_t pid; pids >> pid; ++count) EXPECT_TRUE(diesSoon(pid)) << pid;
  EXPECT_EQ(count, 3);
}

TEST(LaunchSupervisor, sigtermToTheLauncherGives143) {
  const std::string dir = test::TempDir("SupervisorSigterm");
  const auto m = writeScript(dir, "m", "kill -TERM $PPID; exec sleep 30");
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(master(m));
  EXPECT_EQ(sup.Run(), 143);
  EXPECT_EQ(err.str(), "aura-launch: received SIGTERM, stopping\n");
}

TEST(LaunchSupervisor, childrenGetTheEnvironmentAdditions) {
  const std::string dir = test::TempDir("SupervisorEnv");
  const auto m = writeScript(dir, "m", "echo \"token=$AURA_TOKEN lp=$LP_NUM_THREADS\"");
  ::setenv("AURA_TOKEN", "inherited", 1);
  std::ostringstream out, err;
  {
    Supervisor sup(out, err, milliseconds(2000));
    sup.Start({"master", {m}, {{"AURA_TOKEN", "abc"}, {"LP_NUM_THREADS", "2"}}, "", true});
    EXPECT_EQ(sup.Run(), 0);
  }
  ::unsetenv("AURA_TOKEN");
  EXPECT_EQ(out.str(), "[master] token=abc lp=2\n");
}

// Over ssh the token travels on stdin: an ssh stand-in runs the remote
// command with sh, and the program gets AURA_TOKEN while neither command
// line holds it.
TEST(LaunchSupervisor, aRemoteProcessGetsTheTokenOnStdinNotOnItsCommandLine) {
  const std::string dir = test::TempDir("SupervisorRemoteToken");
  writeScript(dir, "ssh", "echo \"ssh args: $*\" >&2; shift 3; exec sh -c \"$*\"");
  const auto m = writeScript(dir, "m", "echo \"token=$AURA_TOKEN lp=$LP_NUM_THREADS args=$*\"");
  const std::string path = std::getenv("PATH");
  ::setenv("PATH", (dir + ":" + path).c_str(), 1);
  std::ostringstream out, err;
  {
    Supervisor sup(out, err, milliseconds(2000));
    sup.Start({"master", {m, "--x"}, {{"AURA_TOKEN", "s3cret"}, {"LP_NUM_THREADS", "2"}}, "node1", true});
    EXPECT_EQ(sup.Run(), 0);
  }
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(out.str(), "[master] token=s3cret lp=2 args=--x\n");
  EXPECT_EQ(err.str().find("s3cret"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("ssh args: -o BatchMode=yes node1 IFS= read -r AURA_TOKEN && export AURA_TOKEN && exec env"),
            std::string::npos)
      << err.str();
}

TEST(LaunchSupervisor, programThatCannotRunIsReportedByItsLabel) {
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(master("/nonexistent/aura-volume"));
  EXPECT_EQ(sup.Run(), 127);
  EXPECT_EQ(err.str(),
            "[master] aura-launch: cannot run /nonexistent/aura-volume: No such file or directory\n"
            "aura-launch: master exited with status 127\n");
}

TEST(LaunchSupervisor, waitForLineReturnsTheRestOfTheLine) {
  const std::string dir = test::TempDir("SupervisorWaitLine");
  const auto ars =
      writeScript(dir, "ars", "echo starting; echo 'aura-ars: listening on 127.0.0.1:5555'; exec sleep 30");
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(service("ars", ars));
  EXPECT_EQ(sup.WaitForLine(0, kArsListeningPrefix, milliseconds(5000)), std::optional<std::string>("127.0.0.1:5555"));
  EXPECT_FALSE(sup.Ended());
  sup.Fail("", 0);
  EXPECT_EQ(sup.Run(), 0);
  EXPECT_EQ(out.str(), "[ars] starting\n[ars] aura-ars: listening on 127.0.0.1:5555\n");
}

TEST(LaunchSupervisor, waitForLineTimesOutWithoutEndingTheRun) {
  const std::string dir = test::TempDir("SupervisorWaitTimeout");
  const auto ars = writeScript(dir, "ars", "exec sleep 30");
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(service("ars", ars));
  const auto start = Clock::now();
  EXPECT_EQ(sup.WaitForLine(0, kArsListeningPrefix, milliseconds(300)), std::nullopt);
  EXPECT_GE(secondsSince(start), 0.3);
  EXPECT_FALSE(sup.Ended());
  sup.Fail("ars did not report its port within 0.3 s", 1);
  EXPECT_EQ(sup.Run(), 1);
  EXPECT_EQ(err.str(), "aura-launch: ars did not report its port within 0.3 s\n");
}

TEST(LaunchSupervisor, waitForLineEndsWhenTheProcessDies) {
  const std::string dir = test::TempDir("SupervisorWaitDies");
  const auto ars = writeScript(dir, "ars", "echo 'bad config' >&2; exit 2");
  std::ostringstream out, err;
  Supervisor sup(out, err, milliseconds(2000));
  sup.Start(service("ars", ars));
  const auto start = Clock::now();
  EXPECT_EQ(sup.WaitForLine(0, kArsListeningPrefix, milliseconds(10000)), std::nullopt);
  EXPECT_LT(secondsSince(start), 3.0);
  EXPECT_TRUE(sup.Ended());
  EXPECT_EQ(sup.Run(), 1);
  EXPECT_EQ(err.str(), "[ars] bad config\naura-launch: ars exited with status 2\n");
}

}  // namespace
}  // namespace aura
