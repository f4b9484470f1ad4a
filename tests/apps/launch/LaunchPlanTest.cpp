#include "launch/LaunchPlan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/LaunchSupport.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

namespace fs = std::filesystem;
using Env = std::vector<std::pair<std::string, std::string>>;
using test::PathGuard;
using test::writeScript;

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
                                        {{"AURA_TOKEN", "tok123"}, {"LP_NUM_THREADS", "8"}},
                                        "",
                                        false}));
  EXPECT_EQ(plan[5], (ProcessSpec{"master",
                                  {"aura-volume", "--config", "cfg/aura.cfg", "--set", "Server.mode=remote", "--set",
                                   "Server.ars=127.0.0.1:4321", "--volume", "head.mhd", "--frames", "3"},
                                  {{"AURA_TOKEN", "tok123"}},
                                  "",
                                  true}));
}

// Not cores / slaves: with every core, a slave whose brick is done first
// leaves its cores to the others' llvmpipe threads (docs/launching.md).
TEST(LaunchPlan, everyLocalSlaveGetsEveryCoreAndAtLeastOneThread) {
  struct Case {
    unsigned cores;
    int slaves;
    const char* threads;
  };
  for (const Case c : {Case{0, 4, "1"}, Case{1, 4, "1"}, Case{2, 4, "2"}, Case{8, 4, "8"}, Case{16, 3, "16"},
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

TEST(LaunchPlan, theExpectedArsEndpointIsTheBindAddressAndThePortOrAPlaceholder) {
  LaunchOptions o = fourLocalSlaves();
  const ArsEndpoint local = ExpectedArsEndpoint(o, "10.1.2.3");
  EXPECT_EQ(local.host, "10.1.2.3");
  EXPECT_EQ(local.port, "<ars-port>");
  EXPECT_EQ(ExpectedArsEndpoint(o, "0.0.0.0").host, "127.0.0.1");
  o.arsPort = 7700;
  o.hosts = {{"node1", 1}};  // remote slaves: the ARS listens on every interface
  const ArsEndpoint remote = ExpectedArsEndpoint(o, "10.1.2.3");
  EXPECT_EQ(remote.host, "127.0.0.1");
  EXPECT_EQ(remote.port, "7700");
}

TEST(LaunchPlan, httpGoesToTheDisplayAndNeedsIt) {
  LaunchOptions o = fourLocalSlaves();
  o.http = 8080;
  try {
    BuildPlan(o, kArs);
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "--http needs --display (the display server serves the viewer)");
  }
  o.display = true;
  const auto plan = BuildPlan(o, kArs, {"127.0.0.1", "7801"});
  EXPECT_EQ(plan[1].label, "display");
  const std::vector<std::string> tail(plan[1].argv.end() - 2, plan[1].argv.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"--http", "8080"}));
}

TEST(LaunchPlan, windowGoesToTheDisplayOnlyAndNeedsIt) {
  LaunchOptions o = fourLocalSlaves();
  o.window = true;
  try {
    BuildPlan(o, kArs);
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "--window needs --display (the display server opens the window)");
  }
  o.display = true;
  const auto plan = BuildPlan(o, kArs, {"127.0.0.1", "7801"});
  ASSERT_EQ(plan[1].label, "display");
  const std::vector<std::string> tail(plan[1].argv.end() - 4, plan[1].argv.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"--set", "Display.mode=window", "--set", "Renderer.context=glfw"}));
  for (const ProcessSpec& p : plan) {
    if (p.label == "display") continue;
    for (const std::string& arg : p.argv) EXPECT_EQ(arg.find("Display.mode"), std::string::npos) << p.label;
  }
}

// The form: --set Display.mode=window reaches the display only, with
// the glfw context a window needs; every other --set still reaches everyone.
TEST(LaunchPlan, aSetOfDisplayModeGoesToTheDisplayOnly) {
  LaunchOptions o = fourLocalSlaves();
  o.overrides = {"Display.mode=window", "Display.width=64"};
  try {
    BuildPlan(o, kArs);
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "--set Display.mode=window needs --display (the display server's setting)");
  }
  o.display = true;
  const auto plan = BuildPlan(o, kArs, {"127.0.0.1", "7801"});
  ASSERT_EQ(plan.size(), 7u);
  for (const ProcessSpec& p : plan) {
    const auto has = [&p](const std::string& arg) {
      return std::find(p.argv.begin(), p.argv.end(), arg) != p.argv.end();
    };
    EXPECT_TRUE(has("Display.width=64")) << p.label;
    EXPECT_EQ(has("Display.mode=window"), p.label == "display") << p.label;
    EXPECT_EQ(has("Renderer.context=glfw"), p.label == "display") << p.label;
  }
  const std::vector<std::string> tail(plan[1].argv.end() - 4, plan[1].argv.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"--set", "Display.mode=window", "--set", "Renderer.context=glfw"}));

  // A later --set wins, as in one process; headless gives no window.
  o.overrides = {"Display.mode=window", "Display.mode=headless"};
  for (const ProcessSpec& p : BuildPlan(o, kArs, {"127.0.0.1", "7801"}))
    EXPECT_EQ(std::count(p.argv.begin(), p.argv.end(), "Renderer.context=glfw"), 0) << p.label;
  o.window = true;
  try {
    BuildPlan(o, kArs);
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "--window contradicts --set Display.mode=headless");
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
  // Slots a a b, cycled: a a b a a. Every slave gets this machine's 6 cores.
  const char* hostOf[] = {"a", "a", "b", "a", "a"};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(plan[1 + i].host, hostOf[i]) << i;
  EXPECT_EQ(CommandLine(plan[1]),
            "ssh -o BatchMode=yes a IFS= read -r AURA_TOKEN '&&' export AURA_TOKEN '&&' exec env LP_NUM_THREADS=6 aura-slave --config /etc/aura.cfg "
            "--set Server.ars=head:4321 --set Server.bind=0.0.0.0 --rank-hint 0");
  EXPECT_EQ(CommandLine(plan[3]),
            "ssh -o BatchMode=yes b IFS= read -r AURA_TOKEN '&&' export AURA_TOKEN '&&' exec env LP_NUM_THREADS=6 aura-slave --config /etc/aura.cfg "
            "--set Server.ars=head:4321 --set Server.bind=0.0.0.0 --rank-hint 2");
  EXPECT_EQ(ExecArgv(plan[3]),
            (std::vector<std::string>{"ssh", "-o", "BatchMode=yes", "b", "IFS=", "read", "-r", "AURA_TOKEN", "&&",
                                      "export", "AURA_TOKEN", "&&", "exec", "env", "LP_NUM_THREADS=6", "aura-slave", "--config", "/etc/aura.cfg", "--set",
                                      "Server.ars=head:4321", "--set", "Server.bind=0.0.0.0", "--rank-hint",
                                      "2"}));
  // The token is on no command line: ssh's stdin carries it.
  EXPECT_EQ(StdinText(plan[3]), "tok123\n");
  EXPECT_EQ(StdinText(plan[0]), "");  // a local process inherits it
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
                                                    "Server.ars=head:4321", "--set", "Server.bind=0.0.0.0",
                                                    "--rank-hint", "0"}));
  EXPECT_EQ(plan[1].env, (Env{{"AURA_TOKEN", "tok123"}, {"LP_NUM_THREADS", "7"}}));
  // A relative --bin-dir is this machine's; the remote shell starts in $HOME.
  o.remoteBinDir = "build/./apps";
  EXPECT_EQ(BuildPlan(o, kArs)[1].argv[0], (fs::current_path() / "build/apps/aura-slave").string());
}

// Local slaves of a session across hosts must be reachable from the other
// hosts too: they listen on every interface and register through --ars-host.
TEST(LaunchPlan, localhostInTheHostFileRunsWithoutSsh) {
  LaunchOptions o = fourLocalSlaves();
  o.arsHost = "head";
  o.cores = 8;
  o.hosts = {{"localhost", 2}, {"node1", 2}};
  const auto plan = BuildPlan(o, kArs);
  EXPECT_EQ(plan[1].host, "");
  EXPECT_EQ(plan[2].host, "");
  EXPECT_EQ(plan[3].host, "node1");
  for (int i : {1, 3}) {
    EXPECT_EQ(plan[i].argv[4], "Server.ars=head:4321") << i;
    EXPECT_EQ(plan[i].argv[6], "Server.bind=0.0.0.0") << i;
  }
  EXPECT_EQ(plan[1].argv[0], "aura-slave");
  EXPECT_EQ(plan[1].env.back().second, "8");  // all 8 cores, also with a second local slave
}

TEST(LaunchPlan, mpirunStartsTheSlavesAsOneProcessOverMpi) {
  LaunchOptions o = fourLocalSlaves();
  o.mpirun = true;
  o.display = true;
  o.overrides = {"SortLast.mode=pipeline"};
  const auto plan = BuildPlan(o, kArs, {"127.0.0.1", "555"});
  ASSERT_EQ(plan.size(), 4u);  // ars, display, the slaves, master
  ProcessSpec slaves{"slaves",
                     {"mpirun", "-np", "4", "--oversubscribe", "-x", "AURA_TOKEN", "-x", "LP_NUM_THREADS",
                      "aura-slave", "--config", "cfg/aura.cfg", "--set", "SortLast.mode=pipeline", "--set",
                      "Server.ars=127.0.0.1:4321", "--set", "SortLast.transport=mpi", "--set",
                      "Server.display=127.0.0.1:555"},
                     {{"AURA_TOKEN", "tok123"}, {"LP_NUM_THREADS", "8"}},
                     "",
                     false};
  slaves.inner = 8;
  EXPECT_EQ(plan[2], slaves);
  EXPECT_TRUE(plan[3].master);
  o.asRoot = true;
  EXPECT_EQ(BuildPlan(o, kArs)[2].argv[4], "--allow-run-as-root");
  o.hosts = {{"node1", 2}};
  EXPECT_THROW(BuildPlan(o, kArs), LaunchError);
}

TEST(LaunchResolvePrograms, mpirunsSlaveIsLookedUpToo) {
  const std::string dir = test::TempDir("ResolveMpirun");
  const std::string pathDir = test::TempDir("ResolveMpirunPath");
  writeScript(dir, "aura-slave", "exit 0");
  writeScript(pathDir, "mpirun", "exit 0");
  PathGuard path(pathDir + ":/bin");
  LaunchOptions o = fourLocalSlaves();
  o.mpirun = true;
  o.master = {"/bin/true"};
  auto plan = BuildPlan(o, kArs);
  plan.erase(plan.begin());  // the ARS, not written here
  ResolvePrograms(plan, dir);
  EXPECT_EQ(plan[0].argv[0], pathDir + "/mpirun");
  EXPECT_EQ(plan[0].argv[plan[0].inner], dir + "/aura-slave");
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

}  // namespace
}  // namespace aura
