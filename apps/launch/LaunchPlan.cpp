#include "launch/LaunchPlan.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>

namespace aura {
namespace {

namespace fs = std::filesystem;

bool isLocalHost(const std::string& host) { return host == "localhost" || host == "127.0.0.1"; }

bool isWildcard(const std::string& host) {
  return host.empty() || host == "0.0.0.0" || host == "::" || host == "[::]";
}

// A --set of Display.mode (Tag.attribute as ApplyOverride spells it).
bool isDisplayMode(const std::string& set) { return set.rfind("Display.mode=", 0) == 0; }

bool isExecutableFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

// llvmpipe threads of a slave when the user set none: every core, not cores /
// slaves, so a slave whose brick is done leaves its cores to the others
// (docs/launching.md, measured).
std::string defaultThreads(const LaunchOptions& o) { return std::to_string(std::max(1u, o.cores)); }

// One mpirun for the n local slaves; MPI gives each its rank, which
// aura-slave passes to the ARS as its hint.
ProcessSpec mpirunSlaves(const LaunchOptions& o, std::vector<std::string> slave, const std::string& display) {
  slave.insert(slave.end(), {"--set", "SortLast.transport=mpi"});
  if (!display.empty()) slave.insert(slave.end(), {"--set", display});
  if (!o.dumpDir.empty()) slave.insert(slave.end(), {"--dump", fs::absolute(o.dumpDir).lexically_normal().string()});
  const auto n = unsigned(o.slaves);
  std::vector<std::string> argv = {"mpirun", "-np", std::to_string(n), "--oversubscribe"};
  if (o.asRoot) argv.push_back("--allow-run-as-root");
  // Passed on explicitly, as mpirun does not for ranks on other nodes.
  argv.insert(argv.end(), {"-x", "AURA_TOKEN", "-x", "LP_NUM_THREADS"});
  ProcessSpec spec{"slaves", argv, {{"AURA_TOKEN", o.token}}, ""};
  spec.inner = spec.argv.size();
  spec.argv.insert(spec.argv.end(), slave.begin(), slave.end());
  spec.env.emplace_back("LP_NUM_THREADS", o.lpNumThreads.empty() ? defaultThreads(o) : o.lpNumThreads);
  return spec;
}

}  // namespace

std::optional<ArsEndpoint> ParseArsAddress(const std::string& hostPort) {
  std::string s = hostPort;
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  const auto colon = s.rfind(':');
  if (colon == std::string::npos) return std::nullopt;
  const std::string port = s.substr(colon + 1);
  if (port.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  const unsigned long p = std::stoul(port);
  if (p < 1 || p > 65535) return std::nullopt;
  const std::string host = s.substr(0, colon);
  return ArsEndpoint{isWildcard(host) ? "127.0.0.1" : host, std::to_string(p)};
}

ArsEndpoint ExpectedArsEndpoint(const LaunchOptions& o, const std::string& configBind) {
  const std::string bind = o.hosts.empty() ? configBind : "0.0.0.0";
  return {isWildcard(bind) ? "127.0.0.1" : bind, o.arsPort ? std::to_string(o.arsPort) : "<ars-port>"};
}

std::vector<ProcessSpec> BuildPlan(const LaunchOptions& o, const ArsEndpoint& ars, const ArsEndpoint& display) {
  if (o.slaves < 1) throw LaunchError("-n must be at least 1 (got " + std::to_string(o.slaves) + ")");
  if (o.master.empty()) throw LaunchError("no master command after --");
  if (!o.outDir.empty() && !o.display) throw LaunchError("--out needs --display (the display server writes the frames)");
  if (o.http && !o.display) throw LaunchError("--http needs --display (the display server serves the viewer)");
  if (o.window && !o.display) throw LaunchError("--window needs --display (the display server opens the window)");
  // Display.mode is the display server's: on a slave or the master a window
  // would open there too. The last --set of it wins, as in one process.
  std::optional<std::string> displayMode;
  for (const std::string& set : o.overrides)
    if (isDisplayMode(set)) displayMode = set.substr(set.find('=') + 1);
  if (displayMode && !o.display)
    throw LaunchError("--set Display.mode=" + *displayMode + " needs --display (the display server's setting)");
  if (o.window && displayMode && *displayMode != "window")
    throw LaunchError("--window contradicts --set Display.mode=" + *displayMode);
  const bool window = o.window || displayMode == "window";
  if (o.mpirun && !o.hosts.empty())
    throw LaunchError("--mpirun starts the slaves on this machine; across hosts run mpirun with its own host file "
                      "(docs/launching.md)");
  const auto n = unsigned(o.slaves);
  const std::string localArs = "Server.ars=" + ars.host + ":" + ars.port;
  const std::string remoteArs = "Server.ars=" + o.arsHost + ":" + ars.port;
  const std::pair<std::string, std::string> token{"AURA_TOKEN", o.token};
  std::vector<ProcessSpec> plan;
  auto withOverrides = [&o](std::vector<std::string> argv, bool display = false) {
    std::vector<std::string> sets;
    for (const std::string& set : o.overrides)
      if (display || !isDisplayMode(set)) sets.insert(sets.end(), {"--set", set});
    argv.insert(argv.begin() + 3, sets.begin(), sets.end());  // in the given order: a later one wins
    return argv;
  };

  ProcessSpec arsSpec{"ars",
                      withOverrides({"aura-ars", "--config", o.config, "--expect", std::to_string(n), "--port",
                                     std::to_string(o.arsPort)}),
                      {token},
                      ""};
  // Remote slaves must reach the ARS, so it listens on every interface.
  if (!o.hosts.empty()) arsSpec.argv.insert(arsSpec.argv.end(), {"--set", "Server.bind=0.0.0.0"});
  plan.push_back(arsSpec);

  // The display comes second: slaves and master need its address.
  const std::string localDisplay = "Server.display=" + display.host + ":" + display.port;
  const std::string remoteDisplay = "Server.display=" + o.arsHost + ":" + display.port;
  if (o.display) {
    ProcessSpec d{"display",
                  withOverrides({"aura-display", "--config", o.config, "--port", "0", "--expect", std::to_string(n)},
                                true),
                  {token},
                  ""};
    if (!o.hosts.empty()) d.argv.insert(d.argv.end(), {"--set", "Server.bind=0.0.0.0"});
    if (!o.outDir.empty()) d.argv.insert(d.argv.end(), {"--out", o.outDir});
    if (o.http) d.argv.insert(d.argv.end(), {"--http", std::to_string(*o.http)});
    // A window needs the glfw context (docs/config.md); the display's alone.
    if (window) d.argv.insert(d.argv.end(), {"--set", "Display.mode=window", "--set", "Renderer.context=glfw"});
    plan.push_back(d);
  }

  // Slave i goes to slot i of the host file's slots (cycled), in file order.
  std::vector<std::string> slotHosts;
  for (const auto& h : o.hosts) slotHosts.insert(slotHosts.end(), h.slots, h.host);
  std::vector<std::string> slaveHost(n);
  for (unsigned i = 0; i < n; ++i) {
    const std::string host = slotHosts.empty() ? "" : slotHosts[i % slotHosts.size()];
    if (!isLocalHost(host)) slaveHost[i] = host;
  }
  // Remote configs and programs are found on the remote host, whose shell
  // starts in $HOME.
  const std::string remoteConfig =
      o.hosts.empty() ? o.config : fs::absolute(o.config).lexically_normal().string();
  const std::string remoteSlave =
      o.remoteBinDir.empty() ? "aura-slave"
                             : (fs::absolute(o.remoteBinDir) / "aura-slave").lexically_normal().string();
  // Across hosts every slave listens on all its interfaces and reaches the
  // ARS by --ars-host, so the ARS records the address it comes from, which
  // its peers on the other hosts reach too (docs/ars.md).
  const bool spread = std::any_of(slaveHost.begin(), slaveHost.end(), [](const auto& h) { return !h.empty(); });
  if (o.mpirun) plan.push_back(mpirunSlaves(o, withOverrides({"aura-slave", "--config", o.config, "--set", localArs}),
                                            o.display ? localDisplay : ""));
  for (unsigned i = 0; i < n && !o.mpirun; ++i) {
    const bool remote = !slaveHost[i].empty();
    std::vector<std::string> argv = {remote ? remoteSlave : "aura-slave", "--config", remote ? remoteConfig : o.config,
                                     "--set", spread ? remoteArs : localArs};
    if (spread) argv.insert(argv.end(), {"--set", "Server.bind=0.0.0.0"});
    argv.insert(argv.end(), {"--rank-hint", std::to_string(i)});
    ProcessSpec s{"slave " + std::to_string(i), withOverrides(std::move(argv)), {token}, slaveHost[i]};
    if (o.display) s.argv.insert(s.argv.end(), {"--set", remote ? remoteDisplay : localDisplay});
    if (!o.dumpDir.empty()) {
      s.argv.push_back("--dump");
      s.argv.push_back(remote ? o.dumpDir : fs::absolute(o.dumpDir).lexically_normal().string());
    }
    // A local slave inherits the user's LP_NUM_THREADS; ssh passes on no environment.
    if (!o.lpNumThreads.empty()) {
      if (remote) s.env.emplace_back("LP_NUM_THREADS", o.lpNumThreads);
    } else {
      s.env.emplace_back("LP_NUM_THREADS", defaultThreads(o));
    }
    plan.push_back(s);
  }

  ProcessSpec master{"master",
                     withOverrides({o.master[0], "--config", o.config, "--set", "Server.mode=remote", "--set", localArs}),
                     {token}, "", true};
  if (o.display) master.argv.insert(master.argv.end(), {"--set", localDisplay});
  master.argv.insert(master.argv.end(), o.master.begin() + 1, o.master.end());
  plan.push_back(master);
  return plan;
}

void ResolvePrograms(std::vector<ProcessSpec>& plan, const std::string& binDir) {
  std::vector<fs::path> dirs;
  if (!binDir.empty()) dirs.emplace_back(binDir);
  if (const char* path = std::getenv("PATH")) {
    std::istringstream parts(path);
    std::string dir;
    while (std::getline(parts, dir, ':')) dirs.emplace_back(dir.empty() ? "." : dir);
  }
  const std::string where = binDir.empty() ? "PATH" : binDir + " and PATH";
  for (auto& spec : plan) {
    if (!spec.host.empty()) continue;
    std::vector<std::size_t> programs{0};
    if (spec.inner) programs.push_back(spec.inner);
    for (const std::size_t i : programs) {
      std::string& program = spec.argv[i];
      if (program.find('/') != std::string::npos) {
        if (!isExecutableFile(program)) throw LaunchError("cannot find " + program);
        continue;
      }
      const auto found = std::find_if(dirs.begin(), dirs.end(),
                                      [&](const fs::path& d) { return isExecutableFile(d / program); });
      if (found == dirs.end()) throw LaunchError("cannot find " + program + " (looked in " + where + ")");
      program = (*found / program).string();
    }
  }
}

}  // namespace aura
