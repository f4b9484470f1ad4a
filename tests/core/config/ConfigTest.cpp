#include "aura/Config.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "aura/Error.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

const std::string kDefaultConfig = AURA_SOURCE_DIR "/config/aura.cfg";

// The message of the ConfigError that `action` throws, or a note that it threw none.
template <class Action>
std::string errorOf(Action action) {
  try {
    action();
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "(no ConfigError)";
}

std::string parseError(const std::string& text) {
  return errorOf([&] { ParseConfig(text, "aura.cfg"); });
}

std::string overrideError(Config& config, const std::string& assignment) {
  return errorOf([&] { ApplyOverride(config, assignment); });
}

std::vector<std::string> processorNames(const ViewportConfig& viewport) {
  std::vector<std::string> names;
  for (const auto& processor : viewport.processors) names.push_back(processor.name);
  return names;
}

// Every setting except the viewports, plugins and file name.
void expectSameSettings(const Config& a, const Config& b) {
  EXPECT_EQ(a.display.width, b.display.width);
  EXPECT_EQ(a.display.height, b.display.height);
  EXPECT_EQ(a.display.mode, b.display.mode);
  EXPECT_EQ(a.display.output, b.display.output);
  EXPECT_EQ(a.display.title, b.display.title);
  EXPECT_EQ(a.server.mode, b.server.mode);
  EXPECT_EQ(a.server.ars, b.server.ars);
  EXPECT_EQ(a.server.bind, b.server.bind);
  EXPECT_EQ(a.server.advertise, b.server.advertise);
  EXPECT_EQ(a.server.token, b.server.token);
  EXPECT_EQ(a.server.framesInFlight, b.server.framesInFlight);
  EXPECT_EQ(a.server.timeoutMs, b.server.timeoutMs);
  EXPECT_EQ(a.server.maxMessageBytes, b.server.maxMessageBytes);
  EXPECT_EQ(a.server.idleTimeoutMs, b.server.idleTimeoutMs);
  EXPECT_EQ(a.server.maxConnections, b.server.maxConnections);
  EXPECT_EQ(a.server.forward, b.server.forward);
  EXPECT_EQ(a.renderer.context, b.renderer.context);
  EXPECT_EQ(a.renderer.framebuffer, b.renderer.framebuffer);
  EXPECT_EQ(a.renderer.method, b.renderer.method);
  EXPECT_EQ(a.renderer.sampling, b.renderer.sampling);
  EXPECT_EQ(a.renderer.slices, b.renderer.slices);
  EXPECT_EQ(a.renderer.shading, b.renderer.shading);
  EXPECT_EQ(a.renderer.preIntegration, b.renderer.preIntegration);
  EXPECT_EQ(a.renderer.earlyTermination, b.renderer.earlyTermination);
  EXPECT_EQ(a.renderer.refinement, b.renderer.refinement);
  EXPECT_EQ(a.renderer.emptySpaceSkipping, b.renderer.emptySpaceSkipping);
  EXPECT_EQ(a.renderer.jitter, b.renderer.jitter);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.renderer.background[i], b.renderer.background[i]) << i;
  EXPECT_EQ(a.sortLast.mode, b.sortLast.mode);
  EXPECT_EQ(a.sortLast.premultiplied, b.sortLast.premultiplied);
  EXPECT_EQ(a.sortLast.order, b.sortLast.order);
  EXPECT_EQ(a.sortLast.balance, b.sortLast.balance);
  EXPECT_EQ(a.sortLast.compose, b.sortLast.compose);
  EXPECT_EQ(a.sortLast.sparse, b.sortLast.sparse);
  EXPECT_EQ(a.sortLast.compress, b.sortLast.compress);
  EXPECT_EQ(a.sortLast.transport, b.sortLast.transport);
  EXPECT_EQ(a.sortLast.overlap, b.sortLast.overlap);
  EXPECT_EQ(a.performance.enabled, b.performance.enabled);
  EXPECT_EQ(a.performance.interval, b.performance.interval);
  EXPECT_EQ(a.performance.output, b.performance.output);
}

TEST(ConfigTest, sortLastExampleHasTheSortLastSlaveChain) {
  const Config c = LoadConfig(std::string(AURA_SOURCE_DIR) + "/config/sortlast.cfg");
  EXPECT_EQ(c.sortLast.mode, "binaryswap");
  const ViewportConfig* slave = c.FindViewport("slave");
  ASSERT_NE(slave, nullptr);
  std::vector<std::string> names;
  for (const auto& p : slave->processors) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"receive", "forward", "sort_last", "opengl", "send_buffer"}));
}

TEST(ConfigTest, defaultConfigFileHasTheDocumentedValues) {
  const Config config = LoadConfig(kDefaultConfig);
  EXPECT_EQ(config.file, kDefaultConfig);
  EXPECT_EQ(config.display.width, 512u);
  EXPECT_EQ(config.display.height, 512u);
  EXPECT_EQ(config.display.mode, "headless");
  EXPECT_EQ(config.display.output, "frames/frame_%04d.png");
  EXPECT_EQ(config.display.title, "Aura");
  EXPECT_EQ(config.server.mode, "local");
  EXPECT_EQ(config.server.ars.ToString(), "127.0.0.1:7700");
  EXPECT_EQ(config.server.bind, "127.0.0.1");
  EXPECT_EQ(config.server.advertise, "");
  EXPECT_EQ(config.server.token, "");
  EXPECT_EQ(config.server.framesInFlight, 2u);
  EXPECT_EQ(config.server.timeoutMs, 5000u);
  EXPECT_EQ(config.server.maxMessageBytes, 536870912u);
  EXPECT_EQ(config.server.idleTimeoutMs, 30000u);
  EXPECT_EQ(config.server.maxConnections, 1024u);
  EXPECT_EQ(config.server.forward, "tree");
  EXPECT_EQ(config.renderer.context, "osmesa");
  EXPECT_EQ(config.renderer.framebuffer, "rgba8");
  EXPECT_EQ(config.renderer.method, "raycast");
  EXPECT_EQ(config.renderer.sampling, 1.0f);
  EXPECT_EQ(config.renderer.slices, 0u);
  EXPECT_TRUE(config.renderer.shading);
  EXPECT_FALSE(config.renderer.preIntegration);
  EXPECT_EQ(config.renderer.earlyTermination, 0.99f);
  EXPECT_EQ(config.renderer.refinement, 2u);
  EXPECT_TRUE(config.renderer.emptySpaceSkipping);
  EXPECT_TRUE(config.renderer.jitter);
  // Opaque black, as users expect of a picture.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(config.renderer.background[i], 0.0f);
  EXPECT_EQ(config.renderer.background[3], 1.0f);
  EXPECT_EQ(config.sortLast.mode, "binaryswap");
  EXPECT_TRUE(config.sortLast.premultiplied);
  EXPECT_EQ(config.sortLast.order, "bsp");
  EXPECT_EQ(config.sortLast.balance, "blocks");
  EXPECT_EQ(config.sortLast.compose, "cpu");
  EXPECT_FALSE(config.sortLast.overlap);
  EXPECT_FALSE(config.performance.enabled);
  EXPECT_EQ(config.performance.interval, 1u);
  EXPECT_EQ(config.performance.output, "aura-perf-%s.csv");
  EXPECT_TRUE(config.plugins.empty());
  // The file documents the built-in defaults, so the two must agree.
  expectSameSettings(config, Config{});

  ASSERT_EQ(config.viewports.size(), 3u);
  ASSERT_NE(config.FindViewport("default"), nullptr);
  ASSERT_NE(config.FindViewport("remote"), nullptr);
  ASSERT_NE(config.FindViewport("slave"), nullptr);
  EXPECT_EQ(processorNames(*config.FindViewport("default")),
            (std::vector<std::string>{"opengl", "present"}));
  EXPECT_EQ(processorNames(*config.FindViewport("remote")), (std::vector<std::string>{"transmit"}));
  // The shipped job is sort-last: a <SortLast> edit there takes effect.
  EXPECT_EQ(processorNames(*config.FindViewport("slave")),
            (std::vector<std::string>{"receive", "forward", "sort_last", "opengl", "send_buffer"}));
  for (const auto& viewport : config.viewports) {
    EXPECT_GT(viewport.line, 0) << viewport.type;
    for (const auto& processor : viewport.processors) {
      EXPECT_EQ(processor.file, kDefaultConfig);
      EXPECT_GT(processor.line, viewport.line) << processor.name;
      EXPECT_TRUE(processor.params.empty()) << processor.name;
    }
  }
}

TEST(ConfigTest, minimalConfigGivesAllDefaults) {
  const Config config = ParseConfig("<Aura/>", "minimal.cfg");
  EXPECT_EQ(config.file, "minimal.cfg");
  expectSameSettings(config, Config{});
  EXPECT_EQ(config.display.width, 512u);
  EXPECT_EQ(config.sortLast.mode, "binaryswap");
  EXPECT_TRUE(config.viewports.empty());
  EXPECT_TRUE(config.plugins.empty());
  EXPECT_EQ(config.FindViewport("default"), nullptr);
}

TEST(ConfigTest, everyAttributeIsReadFromTheFile) {
  const Config config = ParseConfig(
      "<?xml version=\"1.0\"?>\n"
      "<!-- comments are fine anywhere -->\n"
      "<Aura>\n"
      "  <Display width=\"640\" height=\"480\" mode=\"window\" output=\"out/f%%_%-3d.png\"\n"
      "           title=\"Head &amp; neck\"/>\n"
      "  <Server mode=\"remote\" ars=\"render01:7800\" bind=\"0.0.0.0\" advertise=\"10.1.2.3\"\n"
      "          token=\"s3cret\"\n"
      "          framesInFlight=\"64\" timeoutMs=\"3600000\" maxMessageBytes=\"2147483648\"\n"
      "          idleTimeoutMs=\"0\" maxConnections=\"65536\" forward=\"chain\"/>\n"
      "  <Renderer context=\"egl\" framebuffer=\"rgba16f\" slices=\"8192\" method=\"slicing\"\n"
      "            sampling=\"2.5\" shading=\"off\" preIntegration=\"on\" earlyTermination=\"1\"\n"
      "            emptySpaceSkipping=\"off\" jitter=\"off\" refinement=\"16\"\n"
      "            background=\"0.25 0.5  1\t0\"/>\n"
      "  <SortLast mode=\"directsend\" premultiplied=\"off\" order=\"centroid\" compose=\"gl\"\n"
      "            balance=\"blocks\"/>\n"
      "  <Performance enabled=\"on\" interval=\"10\" output=\"perf/%s-100%%.csv\"/>\n"
      "</Aura>\n",
      "full.cfg");
  EXPECT_EQ(config.display.width, 640u);
  EXPECT_EQ(config.display.height, 480u);
  EXPECT_EQ(config.display.mode, "window");
  EXPECT_EQ(config.display.output, "out/f%%_%-3d.png");
  EXPECT_EQ(config.display.title, "Head & neck");
  EXPECT_EQ(config.server.mode, "remote");
  EXPECT_EQ(config.server.ars.ToString(), "render01:7800");
  EXPECT_EQ(config.server.bind, "0.0.0.0");
  EXPECT_EQ(config.server.advertise, "10.1.2.3");
  EXPECT_EQ(config.server.token, "s3cret");
  EXPECT_EQ(config.server.framesInFlight, 64u);
  EXPECT_EQ(config.server.timeoutMs, 3600000u);
  EXPECT_EQ(config.server.maxMessageBytes, 2147483648u);
  EXPECT_EQ(config.server.idleTimeoutMs, 0u);
  EXPECT_EQ(config.server.maxConnections, 65536u);
  EXPECT_EQ(config.server.forward, "chain");
  EXPECT_EQ(config.renderer.context, "egl");
  EXPECT_EQ(config.renderer.framebuffer, "rgba16f");
  EXPECT_EQ(config.renderer.slices, 8192u);
  EXPECT_EQ(config.renderer.method, "slicing");
  EXPECT_EQ(config.renderer.sampling, 2.5f);
  EXPECT_FALSE(config.renderer.shading);
  EXPECT_TRUE(config.renderer.preIntegration);
  EXPECT_EQ(config.renderer.earlyTermination, 1.0f);
  EXPECT_FALSE(config.renderer.emptySpaceSkipping);
  EXPECT_FALSE(config.renderer.jitter);
  EXPECT_EQ(config.renderer.refinement, 16u);
  EXPECT_EQ(config.renderer.background[0], 0.25f);
  EXPECT_EQ(config.renderer.background[1], 0.5f);
  EXPECT_EQ(config.renderer.background[2], 1.0f);
  EXPECT_EQ(config.renderer.background[3], 0.0f);
  EXPECT_EQ(config.sortLast.mode, "directsend");
  EXPECT_FALSE(config.sortLast.premultiplied);
  EXPECT_EQ(config.sortLast.order, "centroid");
  EXPECT_EQ(config.sortLast.balance, "blocks");
  EXPECT_EQ(config.sortLast.compose, "gl");
  EXPECT_TRUE(config.performance.enabled);
  EXPECT_EQ(config.performance.interval, 10u);
  EXPECT_EQ(config.performance.output, "perf/%s-100%%.csv");
}

struct BadInput {
  const char* what;
  std::string text;
  std::string message;
};

TEST(ConfigTest, badInputGivesExactMessage) {
  const std::string roots = "Display, Server, Renderer, SortLast, Viewport, Plugin, Performance";
  const std::vector<BadInput> cases = {
      {"unknown tag", "<Aura>\n  <Display/>\n\n\n\n\n  <Displya/>\n</Aura>",
       "aura.cfg:7: Displya: unknown tag (expected one of: " + roots + ")"},
      {"unknown attribute", "<Aura>\n\n  <Display widht=\"5\"/>\n</Aura>",
       "aura.cfg:3: Display.widht: unknown attribute (expected one of: width, height, mode, "
       "output, title)"},
      {"unknown attribute of a tag written over lines", "<Aura>\n<Server\n  mode=\"local\"\n"
       "  port=\"1\"/>\n</Aura>",
       "aura.cfg:2: Server.port: unknown attribute (expected one of: mode, ars, bind, advertise, token, "
       "framesInFlight, timeoutMs, maxMessageBytes, idleTimeoutMs, maxConnections, forward, display, tls, certificate, "
       "key, ca)"},
      {"attribute of the root", "<Aura version=\"1\"/>",
       "aura.cfg:1: Aura.version: unknown attribute (Aura has no attributes)"},
      {"bad integer", "<Aura>\n<Display width=\"12px\"/>\n</Aura>",
       "aura.cfg:2: Display.width: bad value \"12px\" (expected an integer in [1, 16384])"},
      {"negative integer", "<Aura><Display height=\"-1\"/></Aura>",
       "aura.cfg:1: Display.height: bad value \"-1\" (expected an integer in [1, 16384])"},
      {"integer with a sign", "<Aura><Display height=\"+5\"/></Aura>",
       "aura.cfg:1: Display.height: bad value \"+5\" (expected an integer in [1, 16384])"},
      {"integer with spaces", "<Aura><Display height=\" 5\"/></Aura>",
       "aura.cfg:1: Display.height: bad value \" 5\" (expected an integer in [1, 16384])"},
      {"empty integer", "<Aura><Display width=\"\"/></Aura>",
       "aura.cfg:1: Display.width: empty value (expected an integer in [1, 16384])"},
      {"integer above range", "<Aura><Renderer slices=\"8193\"/></Aura>",
       "aura.cfg:1: Renderer.slices: bad value \"8193\" (expected an integer in [0, 8192])"},
      {"sampling of zero", "<Aura><Renderer sampling=\"0\"/></Aura>",
       "aura.cfg:1: Renderer.sampling: bad value \"0\" (expected a number in (0, 64])"},
      {"sampling above range", "<Aura><Renderer sampling=\"65\"/></Aura>",
       "aura.cfg:1: Renderer.sampling: bad value \"65\" (expected a number in (0, 64])"},
      {"sampling not a number", "<Aura><Renderer sampling=\"nan\"/></Aura>",
       "aura.cfg:1: Renderer.sampling: bad value \"nan\" (expected a number in (0, 64])"},
      {"early termination above 1", "<Aura><Renderer earlyTermination=\"1.5\"/></Aura>",
       "aura.cfg:1: Renderer.earlyTermination: bad value \"1.5\" (expected a number in (0, 1])"},
      {"bad method", "<Aura><Renderer method=\"splatting\"/></Aura>",
       "aura.cfg:1: Renderer.method: bad value \"splatting\" (expected one of: raycast, slicing)"},
      {"integer below range", "<Aura><Server framesInFlight=\"0\"/></Aura>",
       "aura.cfg:1: Server.framesInFlight: bad value \"0\" (expected an integer in [1, 64])"},
      {"integer too large for any type",
       "<Aura><Server timeoutMs=\"99999999999999999999999\"/></Aura>",
       "aura.cfg:1: Server.timeoutMs: bad value \"99999999999999999999999\" (expected an "
       "integer in [1, 3600000])"},
      {"message limit below range", "<Aura><Server maxMessageBytes=\"1023\"/></Aura>",
       "aura.cfg:1: Server.maxMessageBytes: bad value \"1023\" (expected an integer in "
       "[1024, 2147483648])"},
      {"message limit above range", "<Aura><Server maxMessageBytes=\"2147483649\"/></Aura>",
       "aura.cfg:1: Server.maxMessageBytes: bad value \"2147483649\" (expected an integer in "
       "[1024, 2147483648])"},
      {"interval below range", "<Aura><Performance interval=\"0\"/></Aura>",
       "aura.cfg:1: Performance.interval: bad value \"0\" (expected an integer >= 1)"},
      {"bad enum", "<Aura><Renderer context=\"vulkan\"/></Aura>",
       "aura.cfg:1: Renderer.context: bad value \"vulkan\" (expected one of: osmesa, egl, glfw)"},
      {"enum in another case", "<Aura><SortLast mode=\"BinarySwap\"/></Aura>",
       "aura.cfg:1: SortLast.mode: bad value \"BinarySwap\" (expected one of: normal, "
       "binaryswap, directsend, pipeline, stencil)"},
      {"bad on/off", "<Aura><SortLast premultiplied=\"true\"/></Aura>",
       "aura.cfg:1: SortLast.premultiplied: bad value \"true\" (expected one of: on, off)"},
      {"on/off as a digit", "<Aura><Performance enabled=\"1\"/></Aura>",
       "aura.cfg:1: Performance.enabled: bad value \"1\" (expected one of: on, off)"},
      {"duplicate Display", "<Aura>\n<Display/>\n<Display width=\"2\"/>\n</Aura>",
       "aura.cfg:3: Display: duplicate tag (first at line 2)"},
      {"duplicate Performance", "<Aura>\n<Performance/>\n<Renderer/>\n<Performance/>\n</Aura>",
       "aura.cfg:4: Performance: duplicate tag (first at line 2)"},
      {"duplicate Viewport type",
       "<Aura>\n<Viewport type=\"slave\">\n<Processor name=\"opengl\"/>\n</Viewport>\n"
       "<Viewport type=\"slave\">\n<Processor name=\"opengl\"/>\n</Viewport>\n</Aura>",
       "aura.cfg:5: Viewport.type: duplicate viewport \"slave\" (first at line 2)"},
      {"duplicate implicit default Viewport",
       "<Aura>\n<Viewport>\n<Processor name=\"opengl\"/>\n</Viewport>\n"
       "<Viewport type=\"default\">\n<Processor name=\"opengl\"/>\n</Viewport>\n</Aura>",
       "aura.cfg:5: Viewport.type: duplicate viewport \"default\" (first at line 2)"},
      {"bad Viewport type", "<Aura>\n<Viewport type=\"master\">\n<Processor name=\"a\"/>\n"
       "</Viewport>\n</Aura>",
       "aura.cfg:2: Viewport.type: bad value \"master\" (expected one of: default, remote, "
       "slave)"},
      {"unknown Viewport attribute", "<Aura>\n<Viewport kind=\"slave\"/>\n</Aura>",
       "aura.cfg:2: Viewport.kind: unknown attribute (expected one of: type)"},
      {"Viewport without processors", "<Aura>\n<Viewport type=\"remote\">\n</Viewport>\n</Aura>",
       "aura.cfg:2: Viewport: needs at least one Processor"},
      {"unknown tag in Viewport", "<Aura>\n<Viewport>\n<Processor name=\"a\"/>\n<Process/>\n"
       "</Viewport>\n</Aura>",
       "aura.cfg:4: Process: unknown tag (expected one of: Processor)"},
      {"Processor without name", "<Aura>\n<Viewport>\n<Processor slices=\"3\"/>\n</Viewport>\n"
       "</Aura>",
       "aura.cfg:3: Processor.name: missing attribute (expected a lower_snake processor name)"},
      {"Processor with upper-case name",
       "<Aura>\n<Viewport>\n<Processor name=\"OpenGL\"/>\n</Viewport>\n</Aura>",
       "aura.cfg:3: Processor.name: bad value \"OpenGL\" (expected a lower_snake name: "
       "[a-z][a-z0-9_]*)"},
      {"Processor name starting with a digit",
       "<Aura>\n<Viewport>\n<Processor name=\"2d\"/>\n</Viewport>\n</Aura>",
       "aura.cfg:3: Processor.name: bad value \"2d\" (expected a lower_snake name: "
       "[a-z][a-z0-9_]*)"},
      {"Processor with empty name",
       "<Aura>\n<Viewport>\n<Processor name=\"\"/>\n</Viewport>\n</Aura>",
       "aura.cfg:3: Processor.name: empty value (expected a lower_snake name: [a-z][a-z0-9_]*)"},
      {"tag inside Processor",
       "<Aura>\n<Viewport>\n<Processor name=\"a\">\n<Param/>\n</Processor>\n</Viewport>\n</Aura>",
       "aura.cfg:4: Param: unknown tag (Processor has no child tags)"},
      {"ars port zero", "<Aura><Server ars=\"127.0.0.1:0\"/></Aura>",
       "aura.cfg:1: Server.ars: bad value \"127.0.0.1:0\" (expected host:port with port in "
       "[1, 65535])"},
      {"ars port above range", "<Aura><Server ars=\"localhost:65536\"/></Aura>",
       "aura.cfg:1: Server.ars: bad value \"localhost:65536\" (expected host:port with port in "
       "[1, 65535])"},
      {"ars without port", "<Aura><Server ars=\"localhost\"/></Aura>",
       "aura.cfg:1: Server.ars: bad value \"localhost\" (expected host:port with port in "
       "[1, 65535])"},
      {"ars without host", "<Aura><Server ars=\":7700\"/></Aura>",
       "aura.cfg:1: Server.ars: bad value \":7700\" (expected host:port with port in "
       "[1, 65535])"},
      {"empty bind", "<Aura><Server bind=\"\"/></Aura>",
       "aura.cfg:1: Server.bind: empty value (expected a host name or address without spaces)"},
      {"advertise with a space", "<Aura><Server advertise=\"node 1\"/></Aura>",
       "aura.cfg:1: Server.advertise: bad value \"node 1\" (expected empty or a host name or address without "
       "spaces)"},
      {"background with three numbers", "<Aura><Renderer background=\"0 0 0\"/></Aura>",
       "aura.cfg:1: Renderer.background: bad value \"0 0 0\" (expected 4 numbers in [0, 1]"
       ": red green blue alpha)"},
      {"background with five numbers", "<Aura><Renderer background=\"0 0 0 0 0\"/></Aura>",
       "aura.cfg:1: Renderer.background: bad value \"0 0 0 0 0\" (expected 4 numbers in [0, 1]"
       ": red green blue alpha)"},
      {"background out of range", "<Aura><Renderer background=\"0 0 0 1.5\"/></Aura>",
       "aura.cfg:1: Renderer.background: bad value \"0 0 0 1.5\" (expected 4 numbers in [0, 1]"
       ": red green blue alpha)"},
      {"background not a number", "<Aura><Renderer background=\"0 0 0 nan\"/></Aura>",
       "aura.cfg:1: Renderer.background: bad value \"0 0 0 nan\" (expected 4 numbers in [0, 1]"
       ": red green blue alpha)"},
      {"frame pattern without conversion", "<Aura><Display output=\"frame.png\"/></Aura>",
       "aura.cfg:1: Display.output: bad value \"frame.png\" (expected a file pattern with "
       "exactly one integer conversion such as %04d)"},
      {"frame pattern with two conversions", "<Aura><Display output=\"f%d_%d.png\"/></Aura>",
       "aura.cfg:1: Display.output: bad value \"f%d_%d.png\" (expected a file pattern with "
       "exactly one integer conversion such as %04d)"},
      {"frame pattern with a string conversion", "<Aura><Display output=\"%s.png\"/></Aura>",
       "aura.cfg:1: Display.output: bad value \"%s.png\" (expected a file pattern with "
       "exactly one integer conversion such as %04d)"},
      {"frame pattern with a length modifier", "<Aura><Display output=\"%lld.png\"/></Aura>",
       "aura.cfg:1: Display.output: bad value \"%lld.png\" (expected a file pattern with "
       "exactly one integer conversion such as %04d)"},
      {"frame pattern with a huge width", "<Aura><Display output=\"%0999d.png\"/></Aura>",
       "aura.cfg:1: Display.output: bad value \"%0999d.png\" (expected a file pattern with "
       "exactly one integer conversion such as %04d)"},
      {"frame pattern ending in %", "<Aura><Display output=\"%d%\"/></Aura>",
       "aura.cfg:1: Display.output: bad value \"%d%\" (expected a file pattern with "
       "exactly one integer conversion such as %04d)"},
      {"performance pattern with an integer", "<Aura><Performance output=\"perf%d.csv\"/></Aura>",
       "aura.cfg:1: Performance.output: bad value \"perf%d.csv\" (expected a file pattern with "
       "exactly one %s)"},
      {"Plugin without path", "<Aura>\n<Plugin/>\n</Aura>",
       "aura.cfg:2: Plugin.path: missing attribute (expected a shared library path)"},
      {"Plugin with unknown attribute", "<Aura>\n<Plugin file=\"a.so\"/>\n</Aura>",
       "aura.cfg:2: Plugin.file: unknown attribute (expected one of: path)"},
      {"tag inside Display", "<Aura>\n<Display>\n<Width/>\n</Display>\n</Aura>",
       "aura.cfg:3: Width: unknown tag (Display has no child tags)"},
      {"text inside a tag", "<Aura>\n<Display/>\nwidth=5\n</Aura>",
       "aura.cfg:3: Aura: unexpected text (expected only tags)"},
      {"wrong root", "<!-- old format -->\n<Config/>",
       "aura.cfg:2: Config: wrong root tag (expected Aura)"},
      {"second root", "<Aura/>\n<Aura/>",
       "aura.cfg:2: Aura: second root tag (expected a single Aura)"},
      {"no root", "<!-- nothing -->", "aura.cfg:0: Aura: missing root tag (expected Aura)"},
      {"XML syntax error", "<Aura>\n<Display>\n</Aura>",
       "aura.cfg:2: XML: syntax error XML_ERROR_MISMATCHED_ELEMENT (XMLElement name=Display)"},
      {"XML attribute without quotes", "<Aura>\n\n<Display width=5/>\n</Aura>",
       "aura.cfg:3: XML: syntax error XML_ERROR_PARSING_ATTRIBUTE (XMLElement name=Display)"},
      {"empty file", "", "aura.cfg:0: XML: syntax error XML_ERROR_EMPTY_DOCUMENT"},
  };
  for (const auto& bad : cases) {
    EXPECT_EQ(parseError(bad.text), bad.message) << bad.what;
  }
}

TEST(ConfigTest, errorCarriesItsParts) {
  try {
    ParseConfig("<Aura>\n<Renderer framebuffer=\"rgb8\"/>\n</Aura>", "dir/aura.cfg");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.File(), "dir/aura.cfg");
    EXPECT_EQ(error.Line(), 2);
    EXPECT_EQ(error.Key(), "Renderer.framebuffer");
    EXPECT_EQ(error.Value(), "rgb8");
    EXPECT_EQ(error.Expected(), "one of: rgba8, rgba16f, rgba32f");
  }
}

TEST(ConfigTest, missingFileIsAnErrorAtLineZero) {
  const std::string dir = test::TempDir("ConfigTest.missing");
  const std::string path = dir + "/missing.cfg";
  EXPECT_EQ(errorOf([&] { LoadConfig(path); }), path + ":0: file: cannot open file");
  EXPECT_EQ(errorOf([&] { LoadConfig(dir); }), dir + ":0: file: cannot open file");
}

TEST(ConfigTest, loadedFileNamesItselfInErrors) {
  const std::string path = test::TempDir("ConfigTest.load") + "/bad.cfg";
  std::ofstream(path) << "<Aura>\n  <Renderer slices=\"-1\"/>\n</Aura>\n";
  EXPECT_EQ(errorOf([&] { LoadConfig(path); }),
            path + ":2: Renderer.slices: bad value \"-1\" (expected an integer in [0, 8192])");
}

TEST(ConfigTest, processorsKeepOrderParamsAndLines) {
  const Config config = ParseConfig(
      "<Aura>\n"
      "  <Viewport type=\"slave\">\n"
      "    <Processor name=\"receive\" port=\"7701\"/>\n"
      "    <!-- a comment between processors -->\n"
      "    <Processor name=\"volume_raycast\" step=\"0.5\" mode=\"mip\"\n"
      "               colormap=\"\"/>\n"
      "    <Processor name=\"send_buffer\"/>\n"
      "  </Viewport>\n"
      "  <Viewport type=\"remote\"><Processor name=\"transmit\"/></Viewport>\n"
      "</Aura>\n",
      "chain.cfg");
  ASSERT_EQ(config.viewports.size(), 2u);
  const ViewportConfig* slave = config.FindViewport("slave");
  ASSERT_NE(slave, nullptr);
  EXPECT_EQ(slave, &config.viewports[0]);
  EXPECT_EQ(slave->line, 2);
  ASSERT_EQ(slave->processors.size(), 3u);

  const ProcessorConfig& receive = slave->processors[0];
  EXPECT_EQ(receive.name, "receive");
  EXPECT_EQ(receive.file, "chain.cfg");
  EXPECT_EQ(receive.line, 3);
  EXPECT_EQ(receive.params, (std::map<std::string, std::string>{{"port", "7701"}}));

  const ProcessorConfig& raycast = slave->processors[1];
  EXPECT_EQ(raycast.name, "volume_raycast");
  EXPECT_EQ(raycast.line, 5);
  EXPECT_EQ(raycast.params, (std::map<std::string, std::string>{
                                {"colormap", ""}, {"mode", "mip"}, {"step", "0.5"}}));

  EXPECT_EQ(slave->processors[2].name, "send_buffer");
  EXPECT_EQ(slave->processors[2].line, 7);
  EXPECT_TRUE(slave->processors[2].params.empty());

  const ViewportConfig* remote = config.FindViewport("remote");
  ASSERT_NE(remote, nullptr);
  EXPECT_EQ(remote->line, 9);
  EXPECT_EQ(processorNames(*remote), (std::vector<std::string>{"transmit"}));
  EXPECT_EQ(config.FindViewport("default"), nullptr);
}

TEST(ConfigTest, viewportWithoutTypeIsTheDefaultOne) {
  const Config config =
      ParseConfig("<Aura><Viewport><Processor name=\"opengl\"/></Viewport></Aura>", "a.cfg");
  ASSERT_NE(config.FindViewport("default"), nullptr);
  EXPECT_EQ(config.FindViewport("default")->type, "default");
}

TEST(ConfigTest, overridesSetValues) {
  Config config = LoadConfig(kDefaultConfig);
  ApplyOverride(config, "Renderer.framebuffer=rgba32f");
  ApplyOverride(config, "Display.width=1024");
  ApplyOverride(config, "Display.output=out/run.2/f_%05d.png");
  ApplyOverride(config, "Display.title=a=b");
  ApplyOverride(config, "Renderer.background=0.5 0.25 0 1");
  ApplyOverride(config, "SortLast.premultiplied=off");
  ApplyOverride(config, "Server.token=");
  ApplyOverride(config, "Server.ars=10.0.0.2:9000");
  ApplyOverride(config, "Performance.enabled=on");
  EXPECT_EQ(config.renderer.framebuffer, "rgba32f");
  EXPECT_EQ(config.display.width, 1024u);
  EXPECT_EQ(config.display.height, 512u);
  EXPECT_EQ(config.display.output, "out/run.2/f_%05d.png");
  EXPECT_EQ(config.display.title, "a=b");
  EXPECT_EQ(config.renderer.background[0], 0.5f);
  EXPECT_EQ(config.renderer.background[1], 0.25f);
  EXPECT_EQ(config.renderer.background[2], 0.0f);
  EXPECT_EQ(config.renderer.background[3], 1.0f);
  EXPECT_FALSE(config.sortLast.premultiplied);
  EXPECT_EQ(config.server.token, "");
  EXPECT_EQ(config.server.ars.ToString(), "10.0.0.2:9000");
  EXPECT_TRUE(config.performance.enabled);
  EXPECT_EQ(config.file, kDefaultConfig);
  EXPECT_EQ(config.viewports.size(), 3u);
}

TEST(ConfigTest, badOverridesAreRejectedWithExactMessages) {
  const std::string single = "Display, Server, Renderer, SortLast, Performance";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"Renderer.framebufer=rgba32f",
       "command line:0: Renderer.framebufer: unknown attribute (expected one of: context, "
       "framebuffer, method, sampling, slices, shading, preIntegration, earlyTermination, "
       "refinement, emptySpaceSkipping, jitter, background)"},
      {"SortLast.balance=even",
       "command line:0: SortLast.balance: bad value \"even\" (expected one of: off, voxels, blocks)"},
      {"Renderer.framebuffer=rgba64",
       "command line:0: Renderer.framebuffer: bad value \"rgba64\" (expected one of: rgba8, "
       "rgba16f, rgba32f)"},
      {"Display.width=", "command line:0: Display.width: empty value (expected an integer in "
                         "[1, 16384])"},
      {"Display.width=0", "command line:0: Display.width: bad value \"0\" (expected an integer "
                          "in [1, 16384])"},
      {"Renderer.background=1 1 1",
       "command line:0: Renderer.background: bad value \"1 1 1\" (expected 4 numbers in [0, 1]"
       ": red green blue alpha)"},
      {"Foo.bar=1", "command line:0: Foo: unknown tag (expected one of: " + single + ")"},
      {"Viewport.type=slave", "command line:0: Viewport: cannot be set on the command line "
                              "(expected one of: " + single + ")"},
      {"Plugin.path=a.so", "command line:0: Plugin: cannot be set on the command line "
                           "(expected one of: " + single + ")"},
      {"Renderer.slices", "command line:0: Renderer.slices: not in the form Tag.attribute=value"},
      {"slices=3", "command line:0: slices=3: not in the form Tag.attribute=value"},
      {".slices=3", "command line:0: .slices=3: not in the form Tag.attribute=value"},
      {"Renderer.=3", "command line:0: Renderer.=3: not in the form Tag.attribute=value"},
      {"", "command line:0: : not in the form Tag.attribute=value"},
      // Found by ConfigFuzz: the pattern was taken, and FramePath's C string ended at the NUL.
      {std::string("Display.output=\0%d", 18),
       "command line:0: Display.output: a NUL byte in the value (expected a file pattern with exactly one "
       "integer conversion such as %04d)"},
  };
  const Config original = LoadConfig(kDefaultConfig);
  for (const auto& [assignment, message] : cases) {
    Config config = original;
    EXPECT_EQ(overrideError(config, assignment), message) << assignment;
    expectSameSettings(config, original);
  }
}

// Both paths go through one attribute table, so the file and the command line
// accept and reject exactly the same values.
TEST(ConfigTest, fileAndOverrideShareValidation) {
  const std::vector<std::string> assignments = {
      "Display.mode=fullscreen", "Display.output=x.png",       "Server.forward=star",
      "Server.timeoutMs=0",      "Renderer.slices=lots",       "SortLast.order=depth",
      "SortLast.compose=gpu",    "Performance.output=p.csv",   "Performance.interval=-2",
      "Display.hight=5",         "SortLast.premultiplied=yes", "Server.ars=host:port",
      "SortLast.balance=work",
  };
  for (const auto& assignment : assignments) {
    const auto dot = assignment.find('.');
    const auto equals = assignment.find('=');
    const std::string tag = assignment.substr(0, dot);
    const std::string xml = "<Aura><" + tag + " " + assignment.substr(dot + 1, equals - dot - 1) +
                            "=\"" + assignment.substr(equals + 1) + "\"/></Aura>";
    const std::string fromFile = parseError(xml);
    Config config;
    const std::string fromCommandLine = overrideError(config, assignment);
    ASSERT_EQ(fromFile.rfind("aura.cfg:1: ", 0), 0u) << fromFile;
    ASSERT_EQ(fromCommandLine.rfind("command line:0: ", 0), 0u) << fromCommandLine;
    EXPECT_EQ(fromFile.substr(12), fromCommandLine.substr(16)) << assignment;
  }
}

TEST(ConfigTest, pluginPathsAreResolvedAgainstTheConfigFolder) {
  const std::string text =
      "<Aura>\n"
      "  <Plugin path=\"lib/libmy_plugin.so\"/>\n"
      "  <Plugin path=\"/usr/lib/aura/libabsolute.so\"/>\n"
      "  <Plugin path=\"../plugins/./libup.so\"/>\n"
      "</Aura>\n";
  const Config config = ParseConfig(text, "/opt/aura/config/aura.cfg");
  EXPECT_EQ(config.plugins, (std::vector<std::string>{"/opt/aura/config/lib/libmy_plugin.so",
                                                      "/usr/lib/aura/libabsolute.so",
                                                      "/opt/aura/plugins/libup.so"}));

  // A relative config path is relative to the working directory.
  const Config relative = ParseConfig(text, "configs/aura.cfg");
  ASSERT_EQ(relative.plugins.size(), 3u);
  EXPECT_EQ(relative.plugins[0],
            (std::filesystem::current_path() / "configs/lib/libmy_plugin.so").string());

  const std::string dir = test::TempDir("ConfigTest.plugins");
  std::ofstream(dir + "/aura.cfg") << text;
  const Config loaded = LoadConfig(dir + "/aura.cfg");
  ASSERT_EQ(loaded.plugins.size(), 3u);
  EXPECT_EQ(loaded.plugins[0], dir + "/lib/libmy_plugin.so");
}

TEST(ConfigTest, emptyPluginPathIsRejected) {
  EXPECT_EQ(parseError("<Aura>\n<Plugin path=\"\"/>\n</Aura>"),
            "aura.cfg:2: Plugin.path: empty value (expected a shared library path)");
}

TEST(Config, environmentTokenWinsOverTheConfig) {
  const std::vector<std::string> set = {"Server.token=from-config"};
  ::unsetenv("AURA_TOKEN");
  EXPECT_EQ(LoadConfig(kDefaultConfig, set).server.token, "from-config");
  ::setenv("AURA_TOKEN", "from-env", 1);
  EXPECT_EQ(LoadConfig(kDefaultConfig, set).server.token, "from-env");
  ::setenv("AURA_TOKEN", "", 1);
  EXPECT_EQ(LoadConfig(kDefaultConfig, set).server.token, "");
  ::unsetenv("AURA_TOKEN");
}

TEST(Config, addressesAndSparseFormsAreParsedOnce) {
  const Config config = ParseConfig(
      "<Aura><Server ars=\"::1:7800\" display=\"node-3:7900\"/><SortLast sparse=\"rle\"/></Aura>", "aura.cfg");
  EXPECT_EQ(config.server.ars, (Endpoint{"::1", 7800}));
  EXPECT_EQ(config.server.display, (Endpoint{"node-3", 7900}));
  EXPECT_EQ(config.sortLast.sparse, Sparse::Rle);
  EXPECT_EQ(Config().server.display, std::nullopt);
  EXPECT_EQ(ParseConfig("<Aura><Server display=\"\"/></Aura>", "aura.cfg").server.display, std::nullopt);
  EXPECT_EQ(ParseConfig("<Aura><SortLast sparse=\"rect\"/></Aura>", "aura.cfg").sortLast.sparse, Sparse::Rect);
  EXPECT_EQ(Config().sortLast.sparse, Sparse::Rle);
  EXPECT_EQ(Config().sortLast.compress, Compress::Auto);
  EXPECT_EQ(ParseConfig("<Aura><SortLast compress=\"lz4\"/></Aura>", "aura.cfg").sortLast.compress, Compress::Lz4);
  EXPECT_EQ(ParseConfig("<Aura><SortLast compress=\"auto\"/></Aura>", "aura.cfg").sortLast.compress, Compress::Auto);
  EXPECT_EQ(Config().sortLast.transport, "tcp");
  EXPECT_EQ(ParseConfig("<Aura><SortLast transport=\"mpi\"/></Aura>", "aura.cfg").sortLast.transport, "mpi");
  EXPECT_EQ(parseError("<Aura><SortLast transport=\"ib\"/></Aura>"),
            "aura.cfg:1: SortLast.transport: bad value \"ib\" (expected one of: tcp, mpi)");
  EXPECT_EQ(parseError("<Aura><SortLast compress=\"zstd\"/></Aura>"),
            "aura.cfg:1: SortLast.compress: bad value \"zstd\" (expected one of: off, lz4, auto)");
  EXPECT_EQ(parseError("<Aura><SortLast sparse=\"RLE\"/></Aura>"),
            "aura.cfg:1: SortLast.sparse: bad value \"RLE\" (expected one of: off, rect, rle)");
  EXPECT_EQ(parseError("<Aura><Server display=\"node 3:7900\"/></Aura>"),
            "aura.cfg:1: Server.display: bad value \"node 3:7900\" (expected empty or host:port with port in "
            "[1, 65535])");
}

}  // namespace
}  // namespace aura
