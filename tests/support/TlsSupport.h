// TLS test sets made at test time by scripts/make-test-certificates.sh (the
// openssl command): no private key lives in the tree.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <string>

#include "support/TestSupport.h"

namespace aura::test {

struct TestCertificates {
  std::string dir;
  std::string ca, certificate, key;  // dir/ca.pem, dir/node.pem, dir/node-key.pem
};

// A fresh CA and a node certificate it signed, in a TempDir of `name`. Two calls
// with different names give sets that do not trust each other.
inline TestCertificates MakeTestCertificates(const std::string& name) {
  TestCertificates t;
  t.dir = TempDir(name + "-" + std::to_string(::getpid()));  // ctest runs the cases side by side
  const CommandResult r = RunCommand(std::string(AURA_SOURCE_DIR) + "/scripts/make-test-certificates.sh " + t.dir);
  EXPECT_EQ(r.status, 0) << r.output;
  t.ca = t.dir + "/ca.pem";
  t.certificate = t.dir + "/node.pem";
  t.key = t.dir + "/node-key.pem";
  return t;
}

// The --set arguments that turn TLS on with `t`.
inline std::vector<std::string> TlsSettings(const TestCertificates& t) {
  return {"Server.tls=on", "Server.certificate=" + t.certificate, "Server.key=" + t.key, "Server.ca=" + t.ca};
}

}  // namespace aura::test
