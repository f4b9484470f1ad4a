// Emulated cluster nodes for the cross-host tests: network namespaces on a
// bridge, each with its own address, host name and sshd, this machine being
// the head node, built by scripts/netns-cluster.sh (which says more). The
// namespaces share the file system, so the build tree is at the same path on
// every host. Names and subnets are unique per cluster, so tests may run in
// parallel; the destructor tears everything down, also when a test fails,
// and a cluster whose process was killed goes with the next one built.
#pragma once

#include <string>
#include <vector>

#include "support/TestSupport.h"

namespace aura::test {

class NetnsCluster {
 public:
  // Why no cluster can be built here (not root, no CAP_NET_ADMIN, ip or
  // openssh missing, or one of `programs`), or "" if one can.
  static std::string Unavailable(const std::vector<std::string>& programs = {});

  explicit NetnsCluster(unsigned hosts);  // 1-16; std::runtime_error with the script's words
  ~NetnsCluster();                        // netns-cluster.sh down
  NetnsCluster(const NetnsCluster&) = delete;
  NetnsCluster& operator=(const NetnsCluster&) = delete;

  const std::string& Head() const { return head_; }                 // this machine's address on the bridge
  const std::vector<std::string>& Hosts() const { return hosts_; }  // host i's address at [i - 1]
  const std::string& Ssh() const { return ssh_; }                   // an ssh that logs in with the cluster's key
  std::string SshFolder() const;                                    // its folder, for the front of PATH
  std::string PathWithSsh() const;                                  // "PATH=<ssh folder>:$PATH"
  // Runs a command line in host i's namespace (1-based).
  CommandResult Exec(unsigned host, const std::string& command) const;
  // How many processes named `name` (their comm) run in host i's namespace.
  unsigned Count(unsigned host, const std::string& name) const;

 private:
  std::string id_;
  std::string head_;
  std::vector<std::string> hosts_;
  std::vector<std::string> namespaces_;
  std::string ssh_;
};

}  // namespace aura::test

// Skips the current test, with the reason, where no cluster can be built.
#define AURA_REQUIRE_NETNS(...)                                                                     \
  if (const std::string why = ::aura::test::NetnsCluster::Unavailable({__VA_ARGS__}); !why.empty()) \
  GTEST_SKIP() << "no emulated hosts: " << why
