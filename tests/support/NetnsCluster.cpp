#include "support/NetnsCluster.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aura::test {
namespace {

const std::string kScript = std::string("bash ") + AURA_SOURCE_DIR + "/scripts/netns-cluster.sh";

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::string NetnsCluster::Unavailable(const std::vector<std::string>& programs) {
  std::string command = kScript + " check";
  for (const auto& p : programs) command += " " + p;
  const CommandResult r = RunCommand(command + " 2>&1");
  return r.status == 0 ? "" : trimmed(r.output);
}

NetnsCluster::NetnsCluster(unsigned hosts) {
  const CommandResult r =
      RunCommand(kScript + " up " + std::to_string(hosts) + " --owner " + std::to_string(::getpid()) + " 2>&1");
  if (r.status != 0) throw std::runtime_error("netns-cluster.sh up failed: " + r.output);
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq);
    std::string value = line.substr(eq + 1);
    if (value.size() >= 2 && value.front() == '"') value = value.substr(1, value.size() - 2);
    if (key == "AURA_NETNS_ID") id_ = value;
    if (key == "AURA_NETNS_HEAD") head_ = value;
    if (key == "AURA_NETNS_HOSTS") hosts_ = words(value);
    if (key == "AURA_NETNS_NAMESPACES") namespaces_ = words(value);
    if (key == "AURA_NETNS_SSH") ssh_ = value;
  }
  if (id_.empty() || hosts_.size() != hosts || namespaces_.size() != hosts || ssh_.empty())
    throw std::runtime_error("netns-cluster.sh up said: " + r.output);
}

NetnsCluster::~NetnsCluster() { RunCommand(kScript + " down " + id_ + " 2>&1"); }

std::string NetnsCluster::SshFolder() const { return std::filesystem::path(ssh_).parent_path().string(); }

std::string NetnsCluster::PathWithSsh() const {
  const char* path = std::getenv("PATH");
  return "PATH=" + SshFolder() + ":" + (path ? path : "/usr/bin:/bin");
}

CommandResult NetnsCluster::Exec(unsigned host, const std::string& command) const {
  std::string quoted = "'";
  for (char c : command) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return RunCommand("ip netns exec " + namespaces_.at(host - 1) + " sh -c " + quoted + "' 2>&1");
}

unsigned NetnsCluster::Count(unsigned host, const std::string& name) const {
  unsigned n = 0;
  for (const std::string& pid : words(RunCommand("ip netns pids " + namespaces_.at(host - 1)).output)) {
    std::ifstream comm("/proc/" + pid + "/comm");
    std::string c;
    if (std::getline(comm, c) && c == name) ++n;
  }
  return n;
}

}  // namespace aura::test
