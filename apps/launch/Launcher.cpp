#include "launch/Launcher.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "aura/Config.h"
#include "launch/ArsHost.h"
#include "launch/Supervisor.h"

namespace aura {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::string DryRun(const LaunchOptions& options, const std::string& binDir) {
  const Config config = LoadConfig(options.config);
  auto plan = BuildPlan(options, ExpectedArsEndpoint(options, config.server.bind));
  ResolvePrograms(plan, binDir);
  std::string text;
  for (const auto& spec : plan) text += CommandLine(spec) + "\n";
  return text;
}

int Launch(const LaunchOptions& options, const std::string& binDir, std::ostream& out, std::ostream& err) {
  std::vector<ProcessSpec> plan;
  std::chrono::milliseconds failureWait{0};
  try {
    // Checked here once rather than reported by every process.
    const Config config = LoadConfig(options.config);
    // After a failure the others' waits end within Server.timeoutMs (plus
    // kReportMargin per hop, ClusterSession.h): the --set ones count.
    Config withOverrides = config;
    for (const auto& o : options.overrides) ApplyOverride(withOverrides, o);
    CheckTlsSettings(withOverrides);  // the files every process will load
    failureWait = std::chrono::milliseconds(withOverrides.server.timeoutMs) + std::chrono::seconds(1);
    plan = BuildPlan(options, ExpectedArsEndpoint(options, config.server.bind));
    ResolvePrograms(plan, binDir);
    if (std::any_of(plan.begin(), plan.end(), [](const ProcessSpec& p) { return !p.host.empty(); }))
      CheckArsHost(options.arsHost);
  } catch (const std::exception& e) {
    err << "aura-launch: error: " << e.what() << "\n";
    return 1;
  }

  Supervisor supervisor(out, err, options.grace);
  supervisor.SetFailureWait(failureWait);
  try {
    supervisor.Start(plan[0]);
    const auto line = supervisor.WaitForLine(0, kArsListeningPrefix, options.arsTimeout);
    if (!line) {
      if (!supervisor.Ended())
        supervisor.Fail("ars did not report its port within " + SecondsText(options.arsTimeout) + " s", 1);
      return supervisor.Run();
    }
    const auto endpoint = ParseArsAddress(*line);
    if (!endpoint) {
      supervisor.Fail("ars reported a bad address \"" + *line + "\" (expected HOST:PORT)", 1);
      return supervisor.Run();
    }
    std::size_t next = 1;
    ArsEndpoint display;
    if (options.display) {
      plan = BuildPlan(options, *endpoint);
      ResolvePrograms(plan, binDir);
      supervisor.Start(plan[1]);
      const auto shown = supervisor.WaitForLine(1, kDisplayListeningPrefix, options.arsTimeout);
      const auto parsed = shown ? ParseArsAddress(*shown) : std::nullopt;
      if (!parsed) {
        if (!supervisor.Ended())
          supervisor.Fail(shown ? "display reported a bad address \"" + *shown + "\" (expected HOST:PORT)"
                                : "display did not report its port within " + SecondsText(options.arsTimeout) + " s",
                          1);
        return supervisor.Run();
      }
      display = *parsed;
      next = 2;
    }
    plan = BuildPlan(options, *endpoint, display);
    ResolvePrograms(plan, binDir);
    for (std::size_t i = next; i < plan.size() && !supervisor.Ended(); ++i) supervisor.Start(plan[i]);
  } catch (const LaunchError& e) {
    supervisor.Fail(e.what(), 1);
  }
  return supervisor.Run();
}

std::string NewSessionToken() {
  std::ifstream random("/dev/urandom", std::ios::binary);
  unsigned char bytes[16];
  if (!random.read(reinterpret_cast<char*>(bytes), sizeof bytes))
    throw LaunchError("cannot read /dev/urandom for the session token");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes) {
    token += kHex[b >> 4];
    token += kHex[b & 15];
  }
  return token;
}

unsigned AvailableCores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return unsigned(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

std::string ExecutableDirectory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

}  // namespace aura
