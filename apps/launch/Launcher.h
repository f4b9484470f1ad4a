// aura-launch's sequence: check the config, build the plan (LaunchPlan.h),
// start the ARS and wait for its port, then the display server, the slaves
// and the master, and supervise them (Supervisor.h) until the run ends.
#pragma once

#include <ostream>
#include <string>

#include "launch/LaunchPlan.h"

namespace aura {

// The dry run: the command lines of the plan (programs resolved), one per line.
// The ARS port is options.arsPort, or "<ars-port>" when it is 0.
std::string DryRun(const LaunchOptions& options, const std::string& binDir);

// Runs the whole launch: ARS, wait for its port, the rest, then supervise.
// Returns the launcher's exit status. Setup errors are printed to err as
// "aura-launch: message" and give 1.
int Launch(const LaunchOptions& options, const std::string& binDir, std::ostream& out, std::ostream& err);

// Helpers for the options: 32 hex digits from /dev/urandom; the cores this
// process may run on; the folder of the running executable. (The config used
// when --config is not given is aura::DefaultConfigPath(), as for every app.)
std::string NewSessionToken();
unsigned AvailableCores();
std::string ExecutableDirectory();

}  // namespace aura
