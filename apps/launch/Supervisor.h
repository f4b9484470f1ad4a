// Child process supervision for aura-launch: start the processes of a
// plan, forward their output and stop them all together.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "launch/LaunchError.h"
#include "launch/ProcessSpec.h"

namespace aura {

// A wait as the launcher's messages give it, in seconds ("0.4", "10").
std::string SecondsText(std::chrono::milliseconds ms);

// Starts processes and enforces the stop rules. Every child runs in its own
// process group with stdin from /dev/null and SIGKILL as its parent-death
// signal; its stdout and stderr lines go to out and err behind "[label] ".
// The run ends when the master exits (status 0: result 0; otherwise its status,
// or 128 + signal), when any other process fails (non-zero or a signal: reported, result 1; exit 0 is a finished session), or on
// SIGINT/SIGTERM to this process (result 130/143; a second signal skips the
// grace period). Then every process group gets SIGTERM, and SIGKILL after the
// grace period. One Supervisor at a time: it owns the SIGINT, SIGTERM and
// SIGCHLD handlers while it lives.
class Supervisor {
 public:
  Supervisor(std::ostream& out, std::ostream& err, std::chrono::milliseconds grace);
  ~Supervisor();  // stops whatever still runs
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Starts a process; returns its index. Throws LaunchError if pipe or fork fails.
  std::size_t Start(const ProcessSpec& spec);

  // Forwards output until process `index` prints a stdout line starting with
  // prefix and returns the rest of it; nullopt on timeout or when the run ended
  // meanwhile (Ended()).
  std::optional<std::string> WaitForLine(std::size_t index, const std::string& prefix,
                                         std::chrono::milliseconds timeout);

  // Ends the run with a message (printed as "aura-launch: message") and status.
  void Fail(const std::string& message, int status);

  // Supervises until the run ends, stops every process and returns the result.
  // When a process failed, the others first get up to SetFailureWait() to
  // exit on their own: their waits are bounded, and their last lines name
  // the failure as each saw it (the ARS, which runs until it is stopped, is
  // not waited for; a signal to this process cuts the wait short).
  int Run();
  void SetFailureWait(std::chrono::milliseconds wait) { failureWait_ = wait; }

  bool Ended() const { return result_.has_value(); }

 private:
  struct Child;
  void pump(std::chrono::milliseconds wait);
  void readOutput(Child& child);
  void emitLines(Child& child, std::string& buffer, bool isStdout, bool all);
  void reap();
  void awaitExits();
  void stopAll();
  bool anyRunning() const;

  std::ostream& out_;
  std::ostream& err_;
  std::chrono::milliseconds grace_;
  std::vector<Child> children_;
  std::optional<int> result_;
  bool stopping_ = false;
  bool hurry_ = false;  // a second SIGINT/SIGTERM: skip the grace period
  std::chrono::milliseconds failureWait_{0};
  bool failed_ = false;     // the run ended because a process failed
  bool signalled_ = false;  // SIGINT/SIGTERM after the run ended: no more waiting (awaitExits)
  bool stopped_ = false;
  std::optional<std::size_t> watchIndex_;  // WaitForLine(): whose stdout to watch
  std::string watchPrefix_;
  std::optional<std::string> watchLine_;
};

}  // namespace aura
