#include "launch/ProcessSpec.h"

#include <gtest/gtest.h>

#include <string>

#include "launch/LaunchError.h"

namespace aura {
namespace {

TEST(LaunchShellQuoting, quotesOnlyWhatTheShellWouldChange) {
  struct Case {
    const char* word;
    const char* quoted;
  };
  for (const Case c : {Case{"plain-word_1.cfg", "plain-word_1.cfg"}, Case{"Server.ars=h:7700", "Server.ars=h:7700"},
                       Case{"", "''"}, Case{"two words", "'two words'"}, Case{"<ars-port>", "'<ars-port>'"},
                       Case{"it's", "\"it's\""}, Case{"it's $HOME", "'it'\\''s $HOME'"},
                       Case{"a*b", "'a*b'"}}) {
    EXPECT_EQ(ShellQuote(c.word), c.quoted) << c.word;
  }
}

TEST(LaunchShellQuoting, commandLineQuotesEnvironmentValuesAndArguments) {
  const ProcessSpec spec{"master", {"/bin/app", "--title", "my head", "--set", "Server.ars=h:<ars-port>"},
                         {{"AURA_TOKEN", "t"}, {"X", "a b"}}, "", true};
  EXPECT_EQ(CommandLine(spec), "AURA_TOKEN=t X='a b' /bin/app --title 'my head' --set 'Server.ars=h:<ars-port>'");
  ProcessSpec remote = spec;
  remote.host = "node1";
  // The remote words are quoted for the remote shell, then once more locally.
  EXPECT_EQ(CommandLine(remote),
            "ssh -o BatchMode=yes node1 IFS= read -r AURA_TOKEN '&&' export AURA_TOKEN '&&' exec env \"X='a b'\" /bin/app --title \"'my head'\" --set "
            "\"'Server.ars=h:<ars-port>'\"");
  EXPECT_EQ(StdinText(remote), "t\n");
  remote.env[0].second = "two\nlines";
  try {
    StdinText(remote);
    ADD_FAILURE() << "a newline in the token was let through";
  } catch (const LaunchError& e) {
    EXPECT_STREQ(e.what(), "master: AURA_TOKEN holds a newline, which cannot pass to node1 on stdin");
  }
}

}  // namespace
}  // namespace aura
