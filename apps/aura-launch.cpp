// aura-launch: starts the ARS, n slaves, optionally the display server, and
// finally the master on this machine (slaves also over ssh on the hosts of a
// host file), forwards their output and stops them all together.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string_view>

#include "aura/Config.h"
#include "core/runtime/CommandLine.h"
#include "launch/Launcher.h"

namespace {

constexpr const char* kFooter = R"(MASTER:
  Everything after -- is the master command, e.g.
    aura-launch -n 4 -- aura-volume --volume head.mhd --frames 36 --out frames
  aura-launch inserts --config CFG --set Server.mode=remote --set Server.ars=HOST:PORT
  right after the master's program name. aura-ars, aura-slave, aura-display and
  a bare master name are looked up in --bin-dir (default: the folder of
  aura-launch), then in PATH.

ENVIRONMENT:
  AURA_TOKEN      session token for every process (default: a random one)
  LP_NUM_THREADS  llvmpipe threads per slave (default: every core)

EXIT STATUS:
  0 when the master exits with 0; the master's status when it fails; 1 when
  another process exits first or on a launch error; 130/143 on SIGINT/SIGTERM.
  See docs/launching.md.)";

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "localhost";
  return name;
}

}  // namespace

int main(int argc, char** argv) {
  // Everything after the first "--" belongs to the master, untouched by CLI11.
  int split = argc;
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]) == "--") {
      split = i;
      break;
    }

  CLI::App cli{"aura-launch [OPTIONS] -- MASTER [ARGS...]\n"
               "Starts an Aura cluster run: the ARS, n slaves, optionally the display server, then the master;\n"
               "forwards their output and stops them all when the master exits or any of them fails.",
               "aura-launch"};
  aura::LaunchOptions options;
  std::string hostFile;
  std::string binDir;
  double timeoutS = 10.0;
  bool dryRun = false;
  auto* slavesOption = cli.add_option("-n,--slaves", options.slaves,
                                      "number of slaves (default: the slots of --host-file, else 1)");
  cli.add_option("--config", options.config,
                 "aura.cfg for every process (default: " + aura::DefaultConfigSearch() + ")");
  cli.add_option("--set", options.overrides,
                 "override a config value in every process (ARS, display, slaves, master): Tag.attribute=value "
                 "(repeatable), e.g. --set SortLast.mode=pipeline --set Display.width=512; Display.mode goes to "
                 "the display only (Display.mode=window is --window)");
  cli.add_flag("--display", options.display, "also start the display server aura-display");
  cli.add_option("--ars-port", options.arsPort, "port of the ARS (default 0: a free port)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--host-file", hostFile,
                 "start the slaves over ssh on these hosts, round-robin over their slots (lines: HOST [slots=K])");
  cli.add_option("--ars-host", options.arsHost,
                 "this machine's name as the remote slaves reach it (default: the host name)");
  cli.add_option("--bin-dir", binDir,
                 "folder of aura-ars, aura-slave, aura-display (default: aura-launch's folder); with --host-file "
                 "also the remote aura-slave's folder (default: the remote PATH)");
  cli.add_option("--timeout-s", timeoutS, "seconds to wait for the ARS to report its port")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--out", options.outDir, "with --display: the display server writes the final frames to DIR/frame_NNNN.png");
  cli.add_option("--http", options.http, "with --display: the display serves the browser viewer on PORT (0: any free port)")
      ->check(CLI::Range(0, 65535));
  cli.add_flag("--window", options.window,
               "with --display: the display shows the frames in a window and sends its input to the master; "
               "closing it ends the session");
  cli.add_option("--dump", options.dumpDir, "every slave also writes its rendered frames to DIR/rank<R>-frame_NNNN.png");
  cli.add_flag("--mpirun", options.mpirun,
               "start the slaves under mpirun -np N on this machine, compositing over MPI "
               "(--set SortLast.transport=mpi; Aura built with MPI)");
  cli.add_flag("--dry-run", dryRun, "print every command (with its environment) instead of running it");
  cli.footer(kFooter);
  try {
    cli.parse(split, argv);
  } catch (const CLI::ParseError& e) {
    return aura::ExitOnParseError(cli, e, "aura-launch");
  }

  try {
    for (int i = split + 1; i < argc; ++i) options.master.emplace_back(argv[i]);
    if (!hostFile.empty()) {
      options.hosts = aura::ParseHostFile(hostFile);
      if (slavesOption->count() == 0) {
        options.slaves = 0;
        for (const auto& h : options.hosts) options.slaves += int(h.slots);
      }
    }
    if (options.config.empty()) options.config = aura::DefaultConfigPath();
    if (options.arsHost.empty()) options.arsHost = hostName();
    options.remoteBinDir = binDir;
    if (binDir.empty()) binDir = aura::ExecutableDirectory();
    const char* token = std::getenv("AURA_TOKEN");
    options.token = token ? token : aura::NewSessionToken();
    if (const char* lp = std::getenv("LP_NUM_THREADS")) options.lpNumThreads = lp;
    options.cores = aura::AvailableCores();
    options.asRoot = ::geteuid() == 0;
    options.arsTimeout = std::chrono::milliseconds(std::llround(timeoutS * 1000.0));

    if (dryRun) {
      std::cout << aura::DryRun(options, binDir);
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "aura-launch: error: " << e.what() << "\n";
    return aura::kExitError;
  }
  return aura::Launch(options, binDir, std::cout, std::cerr);
}
