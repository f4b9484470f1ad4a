// The rules between settings (ConfigRules.cpp): errors before any GL call,
// warnings for settings that cannot take effect.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "aura/Config.h"
#include "aura/Error.h"

namespace aura {
namespace {

std::string ruleError(const Config& config) {
  try {
    CheckConfigRules(config);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

const char* kReplicaChain =
    "<Aura>\n"
    "  <SortLast mode=\"pipeline\"/>\n"
    "  <Viewport type=\"slave\">\n"
    "    <Processor name=\"receive\"/><Processor name=\"opengl\"/>\n"
    "  </Viewport>\n"
    "</Aura>\n";

TEST(ConfigRules, theShippedConfigsPass) {
  for (const char* name : {"aura.cfg", "sortlast.cfg", "replica.cfg"}) {
    const Config c = LoadConfig(std::string(AURA_SOURCE_DIR) + "/config/" + name);
    EXPECT_NO_THROW(CheckConfigRules(c)) << name;
    EXPECT_EQ(IneffectiveSettings(c), std::vector<std::string>{}) << name;
  }
  // A mode edit takes effect with the sort-last chain, and is reported
  // with the replica chain, which composites nothing.
  for (const char* name : {"aura.cfg", "replica.cfg"}) {
    Config c = LoadConfig(std::string(AURA_SOURCE_DIR) + "/config/" + name);
    ApplyOverride(c, "SortLast.mode=pipeline");
    EXPECT_EQ(IneffectiveSettings(c).size(), std::string(name) == "aura.cfg" ? 0u : 1u) << name;
  }
}

TEST(ConfigRules, aWindowNeedsGlfwAndTheErrorNamesTheLastOfTheTwoSettings) {
  Config c = ParseConfig("<Aura>\n<Display mode=\"window\"/>\n<Renderer context=\"glfw\"/>\n</Aura>\n", "win.cfg");
  EXPECT_NO_THROW(CheckConfigRules(c));
  ApplyOverride(c, "Renderer.context=egl");
  EXPECT_EQ(ruleError(c),
            "command line:0: Display.mode: bad value \"window\" (expected Renderer context=\"glfw\" for a window (it "
            "is \"egl\", which renders off-screen); or mode=\"headless\")");
  c = ParseConfig("<Aura>\n<Renderer context=\"osmesa\"/>\n<Display mode=\"window\"/>\n</Aura>\n", "win.cfg");
  EXPECT_EQ(ruleError(c).rfind("win.cfg:3: Display.mode: bad value \"window\"", 0), 0u) << ruleError(c);
}

// overlap composites on a thread without a GL context: not with compose="gl".
TEST(ConfigRules, overlapNeedsCpuBlending) {
  Config c = ParseConfig("<Aura>\n<SortLast overlap=\"on\"/>\n</Aura>\n", "overlap.cfg");
  EXPECT_TRUE(c.sortLast.overlap);
  EXPECT_NO_THROW(CheckConfigRules(c));
  ApplyOverride(c, "SortLast.compose=gl");
  EXPECT_EQ(ruleError(c), "command line:0: SortLast.overlap: bad value \"on\" (expected compose=\"cpu\": overlap "
                          "composites on a thread of its own, which has no GL context; or overlap=\"off\")");
}

// transport="mpi" needs a build with MPI; the error names the line.
TEST(ConfigRules, theMpiTransportNeedsABuildWithMpi) {
  const Config c = ParseConfig("<Aura>\n<SortLast transport=\"mpi\"/>\n</Aura>\n", "mpi.cfg");
  if (AURA_WITH_MPI) {
    EXPECT_NO_THROW(CheckConfigRules(c));
  } else {
    EXPECT_EQ(ruleError(c), "mpi.cfg:2: SortLast.transport: bad value \"mpi\" (expected \"tcp\": this Aura was built "
                            "without MPI (install libopenmpi-dev and configure with -DAURA_WITH_MPI=ON))");
  }
}

TEST(ConfigRules, aFrameGlCannotAllocateIsAConfigError) {
  Config c;
  ApplyOverride(c, "Display.width=16384");
  ApplyOverride(c, "Display.height=16384");
  EXPECT_EQ(ruleError(c),
            "command line:0: Display.width: bad value \"16384x16384\" (expected a frame whose render target fits 1 GiB: "
            "width x height x 16 bytes (Renderer framebuffer \"rgba8\"), e.g. 8192x8192)");
  ApplyOverride(c, "Display.height=8192");
  EXPECT_NE(ruleError(c), "(no ConfigError)");  // 2 GiB at 16 bytes per pixel
  ApplyOverride(c, "Renderer.framebuffer=rgba16f");
  EXPECT_NO_THROW(CheckConfigRules(c));  // exactly 1 GiB at 8
  ApplyOverride(c, "Display.width=8192");
  ApplyOverride(c, "Renderer.framebuffer=rgba32f");
  EXPECT_NO_THROW(CheckConfigRules(c));
}

TEST(ConfigRules, sortLastWithoutItsProcessorsIsAWarningNamingTheLine) {
  const Config c = ParseConfig(kReplicaChain, "mine.cfg");
  const std::string why =
      " has no effect: the slave chain (mine.cfg:3) has no sort_last before and send_buffer after opengl (see "
      "config/aura.cfg)";
  EXPECT_EQ(IneffectiveSettings(c), std::vector<std::string>{"mine.cfg:2: warning: SortLast" + why});
  Config edited = c;
  ApplyOverride(edited, "SortLast.order=centroid");
  ApplyOverride(edited, "Display.width=64");
  EXPECT_EQ(IneffectiveSettings(edited), (std::vector<std::string>{"mine.cfg:2: warning: SortLast" + why,
                                                                   "command line: warning: SortLast.order" + why}));
}

TEST(ConfigRules, noSortLastSettingMeansNoWarning) {
  const Config c = ParseConfig(
      "<Aura><Viewport type=\"slave\"><Processor name=\"receive\"/><Processor name=\"opengl\"/></Viewport></Aura>",
      "mine.cfg");
  EXPECT_EQ(IneffectiveSettings(c), std::vector<std::string>{});
}

}  // namespace
}  // namespace aura
