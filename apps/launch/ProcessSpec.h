// One process of a launch, and the command line that starts it: as it is on
// this machine, or over ssh on a remote host.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace aura {

// One process of the plan. A remote one (host not empty) runs over ssh; its
// env is passed on the remote command line, but for the secrets (AURA_TOKEN),
// which travel on ssh's stdin (StdinText), never on a command line that `ps`
// shows on either host.
struct ProcessSpec {
  std::string label;                                        // "ars", "slave 0", "display", "master"
  std::vector<std::string> argv;                            // argv[0]: the program
  std::vector<std::pair<std::string, std::string>> env;     // added to the inherited environment
  std::string host;                                         // "": this machine
  bool master = false;                                      // its exit ends the run
  std::size_t inner = 0;  // argv index of a second program to look up (mpirun's aura-slave); 0: none
  bool operator==(const ProcessSpec&) const = default;
};

// The argv that is executed: the spec's own, or ssh -o BatchMode=yes HOST
// [IFS= read -r AURA_TOKEN && export AURA_TOKEN && exec] env K=V... PROGRAM
// ARGS... with the remote words quoted for the remote (POSIX) shell.
std::vector<std::string> ExecArgv(const ProcessSpec& spec);

bool IsSecretEnv(const std::string& key);  // AURA_TOKEN
// What the process reads on its stdin: a remote spec's secrets, one a line
// in env order; "" for a local one (its stdin is /dev/null). LaunchError if a
// secret holds a newline.
std::string StdinText(const ProcessSpec& spec);

// POSIX shell quoting: plain words stay as they are.
std::string ShellQuote(const std::string& word);

// The spec as one shell command line: "K=V ... PROGRAM ARGS" (local) or the
// ssh command, every word quoted.
std::string CommandLine(const ProcessSpec& spec);

}  // namespace aura
