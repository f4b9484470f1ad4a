#include "launch/Launcher.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/TestSupport.h"

namespace aura {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using Env = std::vector<std::pair<std::string, std::string>>;

LaunchOptions fourLocalSlaves() {
  LaunchOptions o;
  o.slaves = 4;
  o.config = "cfg/aura.cfg";
  o.token = "tok123";
  o.cores = 8;
  o.master = {"aura-volume", "--volume", "head.mhd", "--frames", "3"};
  return o;
}

const ArsEndpoint kArs{"127.0.0.1", "4321"};

TEST(LaunchPlan, fourLocalSlavesGetRankHintsThreadsAndTheArsAddress) {
  const auto plan = BuildPlan(fourLocalSlaves(), kArs);
  ASSERT_EQ(plan.size(), 6u);
  EXPECT_EQ(plan[0], (ProcessSpec{"ars",
                                  {"aura-ars", "--config", "cfg/aura.cfg", "--expect", "4", "--port", "0"},
                                  {{"AURA_TOKEN", "tok123"}},
                                  "",
                                  false}));
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(plan[1 + i], (ProcessSpec{"slave " + std::to_string(i),
                                        {"aura-slave", "--config", "cfg/aura.cfg", "--set",
                                         "Server.ars=127.0.0.1:4321", "--rank-hint", std::to_string(i)},
                                        {{"AURA_TOKEN", "tok123"}, {"LP_NUM_THREADS", "2"}},
                                        "",
                                        false}));
  EXPECT_EQ(plan[5], (ProcessSpec{"master",
                                  {"aura-volume", "--config", "cfg/aura.cfg", "--set", "Server.mode=remote", "--set",
                                   "Server.ars=127.0.0.1:4321", "--volume", "head.mhd", "--frames", "3"},
                                  {{"AURA_TOKEN", "tok123"}},
                                  "",
                                  true}));
}

TEST(LaunchPlan, localSlavesShareTheCoresWithAtLeastOneThreadEach) {
  struct Case {
    unsigned cores;
    int slaves;
    const char* threads;
  };
  for (const Case c : {Case{1, 4, "1"}, Case{2, 4, "1"}, Case{8, 4, "2"}, Case{9, 4, "2"}, Case{16, 3, "5"},
                       Case{4, 1, "4"}}) {
    LaunchOptions o = fourLocalSlaves();
    o.cores = c.cores;
    o.slaves = c.slaves;
    const auto plan = BuildPlan(o, kArs);
    for (int i = 0; i < c.slaves; ++i)
      EXPECT_EQ(plan[1 + i].env, (Env{{"AURA_TOKEN", "tok123"}, {"LP_NUM_THREADS", c.threads}}))
          << c.cores << " cores, " << c.slaves << " slaves";
  }
}

TEST(LaunchPlan, userLpNumThreadsIsInheritedNotReplaced) {
  LaunchOptions o = fourLocalSlaves();
  o.lpNumThreads = "3";
  const auto plan = BuildPlan(o, kArs);
  EXPECT_EQ(plan[1].env, (Env{{"AURA_TOKEN", "tok123"}}));
}

TEST(LaunchPlan, displayComesSecondAndSlavesAndMasterGetItsAddress) {
  LaunchOptions o = fourLocalSlaves();
  o.slaves = 2;
  o.display = true;
  o.arsPort = 7700;
  const auto plan = BuildPlan(o, {"10.0.0.5", "7700"}, {"10.0.0.5", "7801"});
  ASSERT_EQ(plan.size(), 5u);
  EXPECT_EQ(plan[0].argv.back(), "7700");
  EXPECT_EQ(plan[1], (ProcessSpec{"display",
                                  {"aura-display", "--config", "cfg/aura.cfg", "--port", "0", "--expect", "2"},
                                  {{"AURA_TOKEN", "tok123"}},
                                  "",
                                  false}));
  EXPECT_EQ(plan[2].argv[4], "Server.ars=10.0.0.5:7700");
  for (std::size_t i : {2u, 3u, 4u}) {
    const auto& argv = plan[i].argv;
    EXPECT_NE(std::find(argv.begin(), argv.end(), "Server.display=10.0.0.5:7801"), argv.end()) << plan[i].label;
  }
  EXPECT_EQ(plan[4].label, "master");
}

TEST(LaunchPlan, overridesGoToEveryProcessRightAfterItsConfig) {
  LaunchOptions o = fourLocalSlaves();
  o.slaves = 2;
  o.display = true;
  o.overrides = {"SortLast.mode=pipeline", "Display.width=512"};
  const auto plan = BuildPlan(o, {"10.0.0.5", "7700"}, {"10.0.0.5", "7801"});
  ASSERT_EQ(plan.size(), 5u);
  for (const ProcessSpec& p : plan) {
    ASSERT_GE(p.argv.size(), 7u) << p.label;
    EXPECT_EQ(p.argv[1], "--config") << p.label;
    EXPECT_EQ(std::vector<std::string>(p.argv.begin() + 3, p.argv.begin() + 7),
              (std::vector<std::string>{"--set", "SortLast.mode=pipeline", "--set", "Display.width=512"}))
        << p.label;
  }
}

TEST(LaunchPlan, badSlaveCountAndMissingMasterAreErrors) {
  LaunchOptions o = fourLocalSlaves();
  o.slaves = 0;
  try {
    BuildPlan(o, kArs);
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "-n must be at least 1 (got 0)");
  }
  o.slaves = 1;
  o.master.clear();
  try {
    BuildPlan(o, kArs);
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "no master command after --");
  }
}

TEST(LaunchHostFile, slotsCommentsAndBlankLines) {
  const auto hosts = ParseHosts(
      "# cluster\n"
      "node1 slots=2\n"
      "\n"
      "   node2   # one slot\n"
      "user@node3\tslots=4 \n",
      "hosts.txt");
  EXPECT_EQ(hosts, (std::vector<HostSlots>{{"node1", 2}, {"node2", 1}, {"user@node3", 4}}));
}

TEST(LaunchHostFile, badLinesNameFileAndLine) {
  struct Case {
    const char* text;
    const char* message;
  };
  for (const Case c : {
           Case{"node1\nnode2 slots=0\n", "hosts.txt:2: bad slots value \"0\" (expected a positive integer)"},
           Case{"node1 slots=x", "hosts.txt:1: bad slots value \"x\" (expected a positive integer)"},
           Case{"node1 slots=", "hosts.txt:1: bad slots value \"\" (expected a positive integer)"},
           Case{"# a\nnode1 cpus=2\n", "hosts.txt:2: unexpected \"cpus=2\" (expected slots=K)"},
           Case{"node1 slots=1 slots=2", "hosts.txt:1: slots given twice"},
           Case{"\n\n-oProxyCommand=x\n", "hosts.txt:3: bad host name \"-oProxyCommand=x\""},
           Case{"no$de\n", "hosts.txt:1: bad host name \"no$de\""},
           Case{"# only a comment\n\n", "hosts.txt: no hosts"},
       }) {
    try {
      ParseHosts(c.text, "hosts.txt");
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const LaunchError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

TEST(LaunchHostFile, missingFileIsAnError) {
  try {
    ParseHostFile("/nonexistent/hosts.txt");
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "cannot read host file /nonexistent/hosts.txt");
  }
}

TEST(LaunchHostFile, readsTheFile) {
  const std::string dir = test::TempDir("HostFileRead");
  std::ofstream(dir + "/hosts") << "a slots=3\nb\n";
  EXPECT_EQ(ParseHostFile(dir + "/hosts"), (std::vector<HostSlots>{{"a", 3}, {"b", 1}}));
}

TEST(LaunchPlan, hostFileStartsSlavesOverSshRoundRobinOverTheSlots) {
  LaunchOptions o = fourLocalSlaves();
  o.config = "/etc/aura.cfg";
  o.slaves = 5;
  o.cores = 6;
  o.arsHost = "head";
  o.hosts = {{"a", 2}, {"b", 1}};
  const auto plan = BuildPlan(o, kArs);
  ASSERT_EQ(plan.size(), 7u);
  EXPECT_EQ(plan[0].argv, (std::vector<std::string>{"aura-ars", "--config", "/etc/aura.cfg", "--expect", "5",
                                                    "--port", "0", "--set", "Server.bind=0.0.0.0"}));
  // Slots a a b, cycled: a a b a a. Host a gets 4 slaves (6/4 -> 1 thread), b one (6).
  const char* hostOf[] = {"a", "a", "b", "a", "a"};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(plan[1 + i].host, hostOf[i]) << i;
  EXPECT_EQ(CommandLine(plan[1]),
            "ssh -o BatchMode=yes a env AURA_TOKEN=tok123 LP_NUM_THREADS=1 aura-slave --config /etc/aura.cfg "
            "--set Server.ars=head:4321 --rank-hint 0");
  EXPECT_EQ(CommandLine(plan[3]),
            "ssh -o BatchMode=yes b env AURA_TOKEN=tok123 LP_NUM_THREADS=6 aura-slave --config /etc/aura.cfg "
            "--set Server.ars=head:4321 --rank-hint 2");
  EXPECT_EQ(ExecArgv(plan[3]),
            (std::vector<std::string>{"ssh", "-o", "BatchMode=yes", "b", "env", "AURA_TOKEN=tok123",
                                      "LP_NUM_THREADS=6", "aura-slave", "--config", "/etc/aura.cfg", "--set",
                                      "Server.ars=head:4321", "--rank-hint", "2"}));
  // The master stays local and talks to the ARS as it reported itself.
  EXPECT_EQ(plan[6].host, "");
  EXPECT_EQ(plan[6].argv[6], "Server.ars=127.0.0.1:4321");
}

TEST(LaunchPlan, remoteSlavesGetAnAbsoluteConfigTheUsersThreadsAndTheBinDir) {
  LaunchOptions o = fourLocalSlaves();
  o.slaves = 1;
  o.config = "cfg/aura.cfg";
  o.arsHost = "head";
  o.lpNumThreads = "7";
  o.remoteBinDir = "/opt/aura/bin";
  o.hosts = {{"node1", 1}};
  const auto plan = BuildPlan(o, kArs);
  const std::string config = (fs::current_path() / "cfg/aura.cfg").string();
  EXPECT_EQ(plan[1].argv, (std::vector<std::string>{"/opt/aura/bin/aura-slave", "--config", config, "--set",
                                                    "Server.ars=head:4321", "--rank-hint", "0"}));
  EXPECT_EQ(plan[1].env, (Env{{"AURA_TOKEN", "tok123"}, {"LP_NUM_THREADS", "7"}}));
}

TEST(LaunchPlan, localhostInTheHostFileRunsWithoutSsh) {
  LaunchOptions o = fourLocalSlaves();
  o.arsHost = "head";
  o.cores = 8;
  o.hosts = {{"localhost", 2}, {"node1", 2}};
  const auto plan = BuildPlan(o, kArs);
  EXPECT_EQ(plan[1].host, "");
  EXPECT_EQ(plan[2].host, "");
  EXPECT_EQ(plan[3].host, "node1");
  EXPECT_EQ(plan[1].argv[4], "Server.ars=127.0.0.1:4321");
  EXPECT_EQ(plan[3].argv[4], "Server.ars=head:4321");
  EXPECT_EQ(plan[1].env.back().second, "4");  // 8 cores over the 2 local slaves
}

TEST(LaunchShellQuoting, quotesOnlyWhatTheShellWouldChange) {
  struct Case {
    const char* word;
    const char* quoted;
  };
  for (const Case c : {Case{"plain-word_1.cfg", "plain-word_1.cfg"}, Case{"Server.ars=h:7700", "Server.ars=h:7700"},
                       Case{"", "''"}, Case{"two words", "'two words'"}, Case{"<ars-port>", "'<ars-port>'"},
                       Case{"it's", "\"it's\""}, Case{"it's $HOME", "'it'\\''s $HOME'"},
                       Case{"a*b", "'a*b'"}}) {
    EXPECT_EQ(ShellQuote(c.word), c.quoted) << c.word;
  }
}

TEST(LaunchShellQuoting, commandLineQuotesEnvironmentValuesAndArguments) {
  const ProcessSpec spec{"master", {"/bin/app", "--title", "my head", "--set", "Server.ars=h:<ars-port>"},
                         {{"AURA_TOKEN", "t"}, {"X", "a b"}}, "", true};
  EXPECT_EQ(CommandLine(spec), "AURA_TOKEN=t X='a b' /bin/app --title 'my head' --set 'Server.ars=h:<ars-port>'");
  ProcessSpec remote = spec;
  remote.host = "node1";
  // The remote words are quoted for the remote shell, then once more locally.
  EXPECT_EQ(CommandLine(remote),
            "ssh -o BatchMode=yes node1 env AURA_TOKEN=t \"X='a b'\" /bin/app --title \"'my head'\" --set "
            "\"'Server.ars=h:<ars-port>'\"");
}

TEST(LaunchArsAddress, parsesHostAndPortAndMapsWildcardsToLoopback) {
  EXPECT_EQ(ParseArsAddress("127.0.0.1:4321")->host, "127.0.0.1");
  EXPECT_EQ(ParseArsAddress("127.0.0.1:4321")->port, "4321");
  EXPECT_EQ(ParseArsAddress("0.0.0.0:80\r")->host, "127.0.0.1");
  EXPECT_EQ(ParseArsAddress("0.0.0.0:80\r")->port, "80");
  EXPECT_EQ(ParseArsAddress("node7:65535")->host, "node7");
  for (const char* bad : {"", "nonsense", "h:", "h:0", "h:65536", "h:12x", ":"})
    EXPECT_FALSE(ParseArsAddress(bad).has_value()) << bad;
}

std::string writeScript(const std::string& dir, const std::string& name, const std::string& body) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
  return path;
}

class PathGuard {
 public:
  explicit PathGuard(const std::string& path) : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", path.c_str(), 1);
  }
  ~PathGuard() { ::setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

TEST(LaunchResolvePrograms, looksInTheBinDirThenInPath) {
  const std::string dir = test::TempDir("ResolveBin");
  const std::string pathDir = test::TempDir("ResolvePath");
  writeScript(dir, "aura-ars", "exit 0");
  writeScript(dir, "aura-slave", "exit 0");
  writeScript(pathDir, "aura-slave", "exit 0");
  writeScript(pathDir, "aura-volume", "exit 0");
  std::ofstream(dir + "/aura-volume") << "not executable\n";
  PathGuard path(pathDir + ":/bin");
  LaunchOptions o = fourLocalSlaves();
  o.slaves = 1;
  auto plan = BuildPlan(o, kArs);
  ResolvePrograms(plan, dir);
  EXPECT_EQ(plan[0].argv[0], dir + "/aura-ars");
  EXPECT_EQ(plan[1].argv[0], dir + "/aura-slave");
  EXPECT_EQ(plan[2].argv[0], pathDir + "/aura-volume");
}

TEST(LaunchResolvePrograms, missingProgramNamesWhereItLooked) {
  const std::string dir = test::TempDir("ResolveMissing");
  writeScript(dir, "aura-ars", "exit 0");
  PathGuard path("/nonexistent");
  LaunchOptions o = fourLocalSlaves();
  auto plan = BuildPlan(o, kArs);
  try {
    ResolvePrograms(plan, dir);
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot find aura-slave (looked in " + dir + " and PATH)");
  }
  o.master = {"./no/such/master"};
  plan = BuildPlan(o, kArs);
  plan.erase(plan.begin() + 1, plan.end() - 1);
  try {
    ResolvePrograms(plan, dir);
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "cannot find ./no/such/master");
  }
}

TEST(LaunchResolvePrograms, remoteSlavesAreNotLookedUpHere) {
  PathGuard path("/nonexistent");
  const std::string dir = test::TempDir("ResolveRemote");
  writeScript(dir, "aura-ars", "exit 0");
  writeScript(dir, "master", "exit 0");
  LaunchOptions o = fourLocalSlaves();
  o.slaves = 1;
  o.master = {dir + "/master"};
  o.hosts = {{"node1", 1}};
  auto plan = BuildPlan(o, kArs);
  ResolvePrograms(plan, dir);
  EXPECT_EQ(plan[1].argv[0], "aura-slave");
  EXPECT_EQ(plan[2].argv[0], dir + "/master");
}

TEST(LaunchSessionToken, isThirtyTwoHexDigitsAndFreshEachTime) {
  const std::string a = NewSessionToken(), b = NewSessionToken();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos) << a;
  EXPECT_NE(a, b);
}

// --- Supervisor, with small shell scripts as children ---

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

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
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

// --- Launch(): the whole sequence with fake programs ---

class LaunchFakeCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    // The master waits until both slaves have spoken, so every line is there.
    writeScript(dir_, "aura-slave", "echo \"slave $* token=$AURA_TOKEN\"; touch " + dir_ + "/up.$$; exec sleep 30");
    writeScript(dir_, "aura-volume", "while [ $(ls " + dir_ + " | grep -c '^up') -lt 2 ]; do sleep 0.02; done\n"
                                     "echo \"master $*\"");
    options_.slaves = 2;
    options_.config = std::string(AURA_SOURCE_DIR) + "/config/aura.cfg";
    options_.token = "t0k";
    options_.cores = 2;
    options_.master = {"aura-volume", "--frames", "1"};
  }
  std::string dir_;
  LaunchOptions options_;
};

TEST_F(LaunchFakeCluster, startsEverythingWithTheReportedArsAddress) {
  writeScript(dir_, "aura-ars", "echo 'aura-ars: listening on 0.0.0.0:40001'; exec sleep 30");
  std::ostringstream out, err;
  EXPECT_EQ(Launch(options_, dir_, out, err), 0);
  const std::string cfg = options_.config;
  EXPECT_NE(out.str().find("[slave 1] slave --config " + cfg +
                           " --set Server.ars=127.0.0.1:40001 --rank-hint 1 token=t0k\n"),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("[master] master --config " + cfg +
                           " --set Server.mode=remote --set Server.ars=127.0.0.1:40001 --frames 1\n"),
            std::string::npos)
      << out.str();
  EXPECT_EQ(err.str(), "");
}

TEST_F(LaunchFakeCluster, silentArsTimesOut) {
  writeScript(dir_, "aura-ars", "exec sleep 30");
  options_.arsTimeout = milliseconds(500);
  std::ostringstream out, err;
  const auto start = Clock::now();
  EXPECT_EQ(Launch(options_, dir_, out, err), 1);
  EXPECT_LT(secondsSince(start), 3.0);
  EXPECT_EQ(err.str(), "aura-launch: ars did not report its port within 0.5 s\n");
  EXPECT_EQ(out.str().find("[slave"), std::string::npos) << out.str();
}

TEST_F(LaunchFakeCluster, arsWithABadAddressIsAnError) {
  writeScript(dir_, "aura-ars", "echo 'aura-ars: listening on somewhere'; exec sleep 30");
  std::ostringstream out, err;
  EXPECT_EQ(Launch(options_, dir_, out, err), 1);
  EXPECT_EQ(err.str(), "aura-launch: ars reported a bad address \"somewhere\" (expected HOST:PORT)\n");
}

TEST_F(LaunchFakeCluster, missingProgramStartsNothing) {
  PathGuard path("/nonexistent");
  std::ostringstream out, err;
  EXPECT_EQ(Launch(options_, dir_, out, err), 1);
  EXPECT_EQ(err.str(), "aura-launch: cannot find aura-ars (looked in " + dir_ + " and PATH)\n");
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace aura
