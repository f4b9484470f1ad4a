#include "launch/HostFile.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "support/TestSupport.h"

namespace aura {
namespace {

TEST(LaunchHostFile, slotsCommentsAndBlankLines) {
  const auto hosts = ParseHosts(
      "# cluster\n"
      "node1 slots=2\n"
      "\n"
      "   node2   # one slot\n"
      "user@node3\tslots=4 \n",
      "hosts.txt");
  EXPECT_EQ(hosts, (std::vector<HostSlots>{{"node1", 2}, {"node2", 1}, {"user@node3", 4}}));
}

TEST(LaunchHostFile, badLinesNameFileAndLine) {
  struct Case {
    const char* text;
    const char* message;
  };
  for (const Case c : {
           Case{"node1\nnode2 slots=0\n", "hosts.txt:2: bad slots value \"0\" (expected a positive integer)"},
           Case{"node1 slots=x", "hosts.txt:1: bad slots value \"x\" (expected a positive integer)"},
           Case{"node1 slots=", "hosts.txt:1: bad slots value \"\" (expected a positive integer)"},
           Case{"# a\nnode1 cpus=2\n", "hosts.txt:2: unexpected \"cpus=2\" (expected slots=K)"},
           Case{"node1 slots=1 slots=2", "hosts.txt:1: slots given twice"},
           Case{"\n\n-oProxyCommand=x\n", "hosts.txt:3: bad host name \"-oProxyCommand=x\""},
           Case{"no$de\n", "hosts.txt:1: bad host name \"no$de\""},
           Case{"# only a comment\n\n", "hosts.txt: no hosts"},
       }) {
    try {
      ParseHosts(c.text, "hosts.txt");
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const LaunchError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

TEST(LaunchHostFile, missingFileIsAnError) {
  try {
    ParseHostFile("/nonexistent/hosts.txt");
    FAIL() << "no error";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "cannot read host file /nonexistent/hosts.txt");
  }
}

TEST(LaunchHostFile, readsTheFile) {
  const std::string dir = test::TempDir("HostFileRead");
  std::ofstream(dir + "/hosts") << "a slots=3\nb\n";
  EXPECT_EQ(ParseHostFile(dir + "/hosts"), (std::vector<HostSlots>{{"a", 3}, {"b", 1}}));
}

}  // namespace
}  // namespace aura
