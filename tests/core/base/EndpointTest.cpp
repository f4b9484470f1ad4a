// host:port addresses: split at the last colon, the port in [1, 65535].
#include "aura/Endpoint.h"

#include <gtest/gtest.h>

#include "support/TestSupport.h"

namespace aura {
namespace {

TEST(Endpoint, splitsAtTheLastColon) {
  EXPECT_EQ(SplitHostPort("127.0.0.1:7700"), (Endpoint{"127.0.0.1", 7700}));
  EXPECT_EQ(SplitHostPort("::1:80"), (Endpoint{"::1", 80}));
  EXPECT_EQ(SplitHostPort("node-3:7700")->ToString(), "node-3:7700");
  EXPECT_EQ(SplitHostPort("node-3:65535"), (Endpoint{"node-3", 65535}));
}

TEST(Endpoint, rejectsAMissingHostOrABadPort) {
  for (const char* bad : {"", "host", "host:", ":80", "host:0", "host:65536", "host:12a", "host:+80", "host:-1",
                          "host:99999999999999999999999"})
    EXPECT_EQ(SplitHostPort(bad), std::nullopt) << bad;
}

}  // namespace
}  // namespace aura
