#include "launch/Launcher.h"

#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <string>

#include "support/LaunchSupport.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using test::PathGuard;
using test::secondsSince;
using test::writeScript;

TEST(LaunchSessionToken, isThirtyTwoHexDigitsAndFreshEachTime) {
  const std::string a = NewSessionToken(), b = NewSessionToken();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos) << a;
  EXPECT_NE(a, b);
}

// --- Launch(): the whole sequence with fake programs ---

class LaunchFakeCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    // The master waits until both slaves have spoken, so every line is there.
    writeScript(dir_, "aura-slave", "echo \"slave $* token=$AURA_TOKEN\"; touch " + dir_ + "/up.$$; exec sleep 30");
    writeScript(dir_, "aura-volume", "while [ $(ls " + dir_ + " | grep -c '^up') -lt 2 ]; do sleep 0.02; done\n"
                                     "echo \"master $*\"");
    options_.slaves = 2;
    options_.config = std::string(AURA_SOURCE_DIR) + "/config/aura.cfg";
    options_.token = "t0k";
    options_.cores = 2;
    options_.master = {"aura-volume", "--frames", "1"};
  }
  std::string dir_;
  LaunchOptions options_;
};

TEST_F(LaunchFakeCluster, startsEverythingWithTheReportedArsAddress) {
  writeScript(dir_, "aura-ars", "echo 'aura-ars: listening on 0.0.0.0:40001'; exec sleep 30");
  std::ostringstream out, err;
  EXPECT_EQ(Launch(options_, dir_, out, err), 0);
  const std::string cfg = options_.config;
  EXPECT_NE(out.str().find("[slave 1] slave --config " + cfg +
                           " --set Server.ars=127.0.0.1:40001 --rank-hint 1 token=t0k\n"),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("[master] master --config " + cfg +
                           " --set Server.mode=remote --set Server.ars=127.0.0.1:40001 --frames 1\n"),
            std::string::npos)
      << out.str();
  EXPECT_EQ(err.str(), "");
}

TEST_F(LaunchFakeCluster, silentArsTimesOut) {
  writeScript(dir_, "aura-ars", "exec sleep 30");
  options_.arsTimeout = milliseconds(500);
  std::ostringstream out, err;
  const auto start = Clock::now();
  EXPECT_EQ(Launch(options_, dir_, out, err), 1);
  EXPECT_LT(secondsSince(start), 3.0);
  EXPECT_EQ(err.str(), "aura-launch: ars did not report its port within 0.5 s\n");
  EXPECT_EQ(out.str().find("[slave"), std::string::npos) << out.str();
}

TEST_F(LaunchFakeCluster, arsWithABadAddressIsAnError) {
  writeScript(dir_, "aura-ars", "echo 'aura-ars: listening on somewhere'; exec sleep 30");
  std::ostringstream out, err;
  EXPECT_EQ(Launch(options_, dir_, out, err), 1);
  EXPECT_EQ(err.str(), "aura-launch: ars reported a bad address \"somewhere\" (expected HOST:PORT)\n");
}

TEST_F(LaunchFakeCluster, missingProgramStartsNothing) {
  PathGuard path("/nonexistent");
  std::ostringstream out, err;
  EXPECT_EQ(Launch(options_, dir_, out, err), 1);
  EXPECT_EQ(err.str(), "aura-launch: error: cannot find aura-ars (looked in " + dir_ + " and PATH)\n");
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace aura
