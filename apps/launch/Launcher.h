// aura-launch's logic: the plan of processes for a run (ARS, slaves, display
// server, master) built from the options, and the Supervisor that starts
// them, forwards their output with a prefix and stops them all together.
//
// BuildPlan() is pure (it only reads the working directory, to make a remote
// config path absolute), so tests check the exact commands; ResolvePrograms(),
// DryRun(), Launch() and the Supervisor touch the system. Remote slaves (from
// a host file) are started over ssh; everything else runs on this machine.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace aura {

// Bad launcher input or a failed start (options, host file, missing program,
// ARS start-up). what() is the message without the "aura-launch: " prefix.
class LaunchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One line of a host file: a host and the number of slaves it takes per round.
struct HostSlots {
  std::string host;
  unsigned slots = 1;
  bool operator==(const HostSlots&) const = default;
};

// Host file syntax (as MPI's): one host per line, optionally "slots=K";
// '#' starts a comment; blank lines are skipped. Errors are
// "FILE:LINE: message"; an unreadable file or one without hosts is an error.
std::vector<HostSlots> ParseHostFile(const std::string& path);
std::vector<HostSlots> ParseHosts(const std::string& text, const std::string& fileName);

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
  std::string dumpDir;                    // --dump: slaves write their frames here ("": not)
  std::string outDir;                     // --out: the display writes the final frames here ("": its config's)
  std::string token;                      // AURA_TOKEN of every process
  std::string lpNumThreads;               // the user's LP_NUM_THREADS; "": pick per slave
  unsigned cores = 1;                     // cores of this machine
  std::chrono::milliseconds arsTimeout{10000};  // wait for the ARS's "listening on" line
  std::chrono::milliseconds grace{2000};  // SIGTERM to SIGKILL when stopping
};

// One process of the plan. A remote one (host not empty) runs over ssh; its
// env is passed on the remote command line.
struct ProcessSpec {
  std::string label;                                        // "ars", "slave 0", "display", "master"
  std::vector<std::string> argv;                            // argv[0]: the program
  std::vector<std::pair<std::string, std::string>> env;     // added to the inherited environment
  std::string host;                                         // "": this machine
  bool master = false;                                      // its exit ends the run
  bool operator==(const ProcessSpec&) const = default;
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

// The processes in start order: ARS, display (if asked: --port 0 --expect n;
// slaves and master get Server.display from `display`), slaves 0..n-1, master.
// Local slaves get LP_NUM_THREADS = max(1, cores / local slaves) unless the user
// set it; remote ones max(1, cores / slaves on that host). Programs are bare
// names (master: as given) until ResolvePrograms(). Throws LaunchError for n < 1
// or a missing master command.
std::vector<ProcessSpec> BuildPlan(const LaunchOptions& options, const ArsEndpoint& ars,
                                   const ArsEndpoint& display = {"127.0.0.1", "<display-port>"});

// Replaces argv[0] of every local process by the program found in binDir, else
// in PATH; a name with a '/' is used as it is. Remote processes keep theirs.
// Throws LaunchError "cannot find NAME (looked in DIR and PATH)".
void ResolvePrograms(std::vector<ProcessSpec>& plan, const std::string& binDir);

// The argv that is executed: the spec's own, or ssh -o BatchMode=yes HOST env
// K=V... PROGRAM ARGS... with the remote words quoted for the remote shell.
std::vector<std::string> ExecArgv(const ProcessSpec& spec);

// POSIX shell quoting: plain words stay as they are.
std::string ShellQuote(const std::string& word);

// The spec as one shell command line: "K=V ... PROGRAM ARGS" (local) or the
// ssh command, every word quoted.
std::string CommandLine(const ProcessSpec& spec);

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
  int Run();

  bool Ended() const { return result_.has_value(); }

 private:
  struct Child;
  void pump(std::chrono::milliseconds wait);
  void readOutput(Child& child);
  void emitLines(Child& child, std::string& buffer, bool isStdout, bool all);
  void reap();
  void stopAll();
  bool anyRunning() const;

  std::ostream& out_;
  std::ostream& err_;
  std::chrono::milliseconds grace_;
  std::vector<Child> children_;
  std::optional<int> result_;
  bool stopping_ = false;
  bool hurry_ = false;  // a second SIGINT/SIGTERM: skip the grace period
  bool stopped_ = false;
  std::optional<std::size_t> watchIndex_;  // WaitForLine(): whose stdout to watch
  std::string watchPrefix_;
  std::optional<std::string> watchLine_;
};

}  // namespace aura
