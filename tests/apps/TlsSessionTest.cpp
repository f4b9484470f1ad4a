// A whole session over TLS (<Server tls="on">) through aura-launch: ARS, two
// slaves compositing by binary swap, the display and the master, every link
// encrypted, give the frames one process renders alone. And the config
// errors of TLS, each naming the file and line (or the command line) of the
// setting at fault.
#include <gtest/gtest.h>

#include "aura/Config.h"
#include "aura/Error.h"
#include "support/SortLastOracle.h"
#include "support/TestSupport.h"
#include "support/TlsSupport.h"

namespace aura {
namespace {

TEST(TlsSession, twoSlavesOverTlsCompositeToTheOneRankImage) {
  const test::TestCertificates certificates = test::MakeTestCertificates("TlsSession-certificates");
  const std::string dir = test::TempDir("TlsSession-binaryswap-2");
  test::VolumeOracle o;
  o.mode = "binaryswap";
  const test::OracleScene scene = test::WriteVolumeScene(dir, o);
  ASSERT_NO_FATAL_FAILURE(test::RenderReference(scene));
  ASSERT_NO_FATAL_FAILURE(test::RenderOnRanks(scene, 2, "tls", test::TlsSettings(certificates)));
  test::ExpectMatchesReference(scene, dir + "/tls");
  const std::string log = test::ReadFile(dir + "/tls.log");
  for (const char* service : {"aura-ars", "aura-display"})
    EXPECT_NE(log.find(std::string(service) + ": TLS with " + certificates.certificate + ", peers checked against " +
                       certificates.ca + "\n"),
              std::string::npos)
        << log;
}

TEST(TlsSession, aLaunchWithTlsButNoKeyFailsBeforeStartingAnything) {
  const test::TestCertificates certificates = test::MakeTestCertificates("TlsSession-nokey");
  const test::CommandResult r = test::RunCommand(
      test::Program("aura-launch") + " -n 1 --set Server.tls=on --set Server.certificate=" + certificates.certificate +
      " --set Server.ca=" + certificates.ca + " -- aura-volume 2>&1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("aura-launch: error: command line:0: Server.tls: \"on\" needs Server key=\"PATH\" too"),
            std::string::npos)
      << r.output;
}

std::string tlsError(const std::string& server) {
  try {
    CheckTlsSettings(ParseConfig("<Aura>\n" + server + "\n</Aura>\n", "tls.cfg"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

std::string serverTag(const std::string& certificate, const std::string& key, const std::string& ca) {
  return "<Server tls=\"on\" certificate=\"" + certificate + "\" key=\"" + key + "\" ca=\"" + ca + "\"/>";
}

TEST(TlsConfig, eachBadFileIsAnErrorOnItsLine) {
  const test::TestCertificates a = test::MakeTestCertificates("TlsConfig-a");
  const test::TestCertificates b = test::MakeTestCertificates("TlsConfig-b");
  EXPECT_EQ(tlsError(serverTag(a.certificate, a.key, a.ca)), "(no ConfigError)");
  EXPECT_EQ(tlsError("<Server tls=\"off\" certificate=\"/nonexistent\"/>"), "(no ConfigError)");
  EXPECT_EQ(tlsError("<Server tls=\"on\"/>"),
            "tls.cfg:2: Server.tls: \"on\" needs Server certificate=\"PATH\" too (a PEM file; "
            "scripts/make-test-certificates.sh makes a test set)");
  EXPECT_EQ(tlsError(serverTag(a.certificate, b.key, a.ca)),
            "tls.cfg:2: Server.key: " + b.key + ": does not match Server.certificate " + a.certificate);
  EXPECT_EQ(tlsError(serverTag(a.dir + "/none.pem", a.key, a.ca)),
            "tls.cfg:2: Server.certificate: " + a.dir + "/none.pem: cannot be read");
  EXPECT_EQ(tlsError(serverTag(a.certificate, a.key, a.key)).rfind("tls.cfg:2: Server.ca: " + a.key +
                                                                       ": not a PEM certificate (", 0),
            0u);
}

}  // namespace
}  // namespace aura
