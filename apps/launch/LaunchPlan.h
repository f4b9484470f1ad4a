// The plan of a launch: which processes (ARS, display server, slaves,
// master) run on which host with which arguments and environment, built
// from aura-launch's options.
//
// BuildPlan() is pure (it only reads the working directory, to make a remote
// config path absolute), so tests check the exact commands;
// ResolvePrograms() looks at the file system. Remote slaves (from a host
// file) are started over ssh; everything else runs on this machine.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "launch/HostFile.h"
#include "launch/LaunchError.h"
#include "launch/ProcessSpec.h"

namespace aura {

struct LaunchOptions {
  int slaves = 1;                         // -n
  std::string config;                     // --config, given to every process
  std::vector<std::string> overrides;     // --set Tag.attr=value, given to every process after --config
  bool display = false;                   // also start aura-display
  unsigned arsPort = 0;                   // 0: the ARS picks a free port
  std::vector<HostSlots> hosts;           // empty: every slave on this machine
  std::string arsHost;                    // this machine's name as remote slaves reach it
  std::string remoteBinDir;               // remote aura-slave path prefix; "": the remote PATH
  std::vector<std::string> master;        // the master command: program, then arguments
  bool mpirun = false;                    // --mpirun: the slaves under mpirun, compositing over MPI
  bool asRoot = false;                    // aura-launch runs as root (mpirun refuses it unless told)
  std::string dumpDir;                    // --dump: slaves write their frames here ("": not)
  std::string outDir;                     // --out: the display writes the final frames here ("": its config's)
  std::optional<unsigned> http;           // --http: the display's browser viewer port
  bool window = false;                    // --window: the display shows the frames in a window
  std::string token;                      // AURA_TOKEN of every process
  std::string lpNumThreads;               // the user's LP_NUM_THREADS; "": pick per slave
  unsigned cores = 1;                     // cores of this machine
  std::chrono::milliseconds arsTimeout{10000};  // wait for the ARS's "listening on" line
  std::chrono::milliseconds grace{2000};  // SIGTERM to SIGKILL when stopping
};

// Where the clients find the ARS: host as the ARS reported it (a wildcard
// address becomes 127.0.0.1) and the port, or "<ars-port>" in a dry run.
struct ArsEndpoint {
  std::string host = "127.0.0.1";
  std::string port = "<ars-port>";
};

// Parses the HOST:PORT of the ARS's "aura-ars: listening on HOST:PORT" line;
// nullopt if it is not of that form.
std::optional<ArsEndpoint> ParseArsAddress(const std::string& hostPort);
inline constexpr const char* kArsListeningPrefix = "aura-ars: listening on ";
inline constexpr const char* kDisplayListeningPrefix = "aura-display: listening on ";

// Where the ARS will listen as far as can be known before it starts: the
// config's Server.bind (every interface with a host file) and
// options.arsPort, or "<ars-port>" when it is 0.
ArsEndpoint ExpectedArsEndpoint(const LaunchOptions& options, const std::string& configBind);

// The processes in start order: ARS, display (if asked: --port 0 --expect n;
// slaves and master get Server.display from `display`), slaves 0..n-1, master.
// With mpirun one "slaves" process stands for the n slaves: mpirun -np n
// --oversubscribe aura-slave ... --set SortLast.transport=mpi (each slave's
// rank hint is then MPI's rank).
// Every slave gets LP_NUM_THREADS = max(1, cores) unless the user set it (the
// cores of this machine, also for remote ones). Programs are bare
// names (master: as given) until ResolvePrograms(). Throws LaunchError for n < 1
// or a missing master command.
std::vector<ProcessSpec> BuildPlan(const LaunchOptions& options, const ArsEndpoint& ars,
                                   const ArsEndpoint& display = {"127.0.0.1", "<display-port>"});

// Replaces argv[0] (and argv[inner]) of every local process by the program
// found in binDir, else in PATH; a name with a '/' is used as it is. Remote processes keep theirs.
// Throws LaunchError "cannot find NAME (looked in DIR and PATH)".
void ResolvePrograms(std::vector<ProcessSpec>& plan, const std::string& binDir);

}  // namespace aura
