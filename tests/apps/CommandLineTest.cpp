// The command-line conventions of every program in apps/: usage errors are
// "program: error: ..." with exit status 2, --help names the real default
// config, progress appears on a terminal only, and --quiet silences it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/cluster/FramePackets.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

using Result = test::CommandResult;

const char* const kPrograms[] = {"aura-volume", "aura-ars", "aura-slave", "aura-display", "aura-launch"};

Result run(const std::string& program, const std::string& args) {
  return test::RunCommand(test::Program(program) + " " + args + " 2>&1");
}

// Runs under a pseudo-terminal (util-linux script), so stderr is a TTY.
Result runOnTerminal(const std::string& command) {
  return test::RunCommand("script -qec '" + command + "' /dev/null 2>&1 </dev/null");
}

TEST(CommandLine, anUnknownOptionIsAUsageErrorInEveryProgram) {
  for (const char* program : kPrograms) {
    // aura-ars would first miss its required --expect.
    const Result r = run(program, std::string(program) == "aura-ars" ? "--expect 1 --no-such-option" : "--no-such-option");
    EXPECT_EQ(r.status, 2) << program << ": " << r.output;
    EXPECT_EQ(r.output.rfind(std::string(program) + ": error: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find("--no-such-option"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("(see " + std::string(program) + " --help)"), std::string::npos) << r.output;
  }
}

// --expect is bounded by the same kMaxWorldSize that the display checks a
// piece's world size against, not by a number of its own.
TEST(CommandLine, expectAboveTheMaxWorldSizeIsAUsageError) {
  const std::string limit = std::to_string(kMaxWorldSize);
  for (const char* program : {"aura-ars", "aura-display"}) {
    const Result r = run(program, "--expect " + std::to_string(kMaxWorldSize + 1) + " --port 0");
    EXPECT_EQ(r.status, 2) << program << ": " << r.output;
    EXPECT_EQ(r.output, std::string(program) + ": error: --expect: Value " + std::to_string(kMaxWorldSize + 1) +
                            " not in range 1 to " + limit + " (see " + program + " --help)\n");
  }
}

TEST(CommandLine, helpNamesTheInstalledDefaultConfigOfThisBuild) {
  // The build tree has the prefix's layout: lib/ next to share/aura/.
  const std::string installed = (std::filesystem::canonical(AURA_BINARY_DIR) / "share/aura/aura.cfg").string();
  for (const char* program : kPrograms) {
    const Result r = run(program, "--help");
    EXPECT_EQ(r.status, 0) << program;
    EXPECT_NE(r.output.find(installed), std::string::npos) << program << ": " << r.output;
  }
}

TEST(CommandLine, aBadSizeIsAUsageErrorAndAWindowWithoutGlfwAnError) {
  Result r = run("aura-volume", "--boxes 1 --size 64by64");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output, "aura-volume: error: --size 64by64: expected WxH, e.g. 512x512 (see aura-volume --help)\n");
  r = run("aura-volume", "--config " + std::string(AURA_SOURCE_DIR) + "/config/aura.cfg --boxes 1 --frames 1 "
                         "--set Display.mode=window");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("aura-volume: error: command line:0: Display.mode: bad value \"window\" (expected "
                          "Renderer context=\"glfw\" for a window"),
            std::string::npos)
      << r.output;
  r = run("aura-volume", "--boxes 1 --frames 1 --size 16384x16384");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("Display.width: bad value \"16384x16384\" (expected a frame whose render target fits 1 GiB"),
            std::string::npos)
      << r.output;
}

TEST(CommandLine, progressIsOneUpdatingLineOnATerminalOnly) {
  const std::string out = test::TempDir("CommandLineProgress");
  const std::string volume = test::Program("aura-volume") + " --config " + AURA_SOURCE_DIR +
                             "/config/aura.cfg --boxes 2 --frames 3 --size 32x32 --out " + out;
  Result r = test::RunCommand(volume + " 2>&1");  // a pipe: no progress
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
  EXPECT_EQ(r.output.rfind("aura-volume: 3 frames, median ", 0), 0u) << r.output;

  r = runOnTerminal(volume);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\raura-volume: frame 3/3\x1b[K"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\r\x1b[K"), std::string::npos) << r.output;  // cleared before the summary

  r = runOnTerminal(volume + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "") << r.output;
}

}  // namespace
}  // namespace aura
