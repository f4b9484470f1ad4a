// The correctness oracle of sort-last rendering, through the real processes
// on loopback (ARS, n slaves, the display server and the master): for every
// compositing mode, rank count, framebuffer format and three viewpoints, the
// display's final frame equals the frame one process renders from the whole
// volume. Tolerances: rgba32f max 1e-4 (the frames travel as 16-bit PNGs,
// within 7.7e-6 each); rgba8 max 4/255 and mean 0.5/255 (each rank rounds
// its float render to 8 bits once, and every `over` rounds again).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>

#include "aura/Image.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

// A 24x20x16 uint16 volume with smooth structure in every direction, as
// MetaImage. 16-bit on purpose: llvmpipe (like GPUs) filters 8-bit textures
// with 8-bit weights, so where a brick's texture coordinate rounds apart
// from the whole volume's a sample moves by up to 1/256 of a voxel step,
// about 4e-4 after compositing, above the rgba32f tolerance; 16-bit
// textures are filtered in float. docs/sortlast.md explains it.
std::string writeVolume(const std::string& dir) {
  std::ofstream raw(dir + "/vol.raw", std::ios::binary);
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 24; ++x) {
        const double v = 128 + 60 * std::sin(0.35 * x + 0.3 * z) * std::cos(0.3 * y) + 50 * std::cos(0.4 * z - 0.25 * x);
        const auto u = std::uint16_t(std::clamp(std::lround(v * 257), 0L, 65535L));
        raw.put(char(u & 0xFF)).put(char(u >> 8));
      }
  std::ofstream mhd(dir + "/vol.mhd");
  mhd << "ObjectType = Image\nNDims = 3\nDimSize = 24 20 16\nElementType = MET_USHORT\n"
         "ElementSpacing = 1 1 1.5\nElementByteOrderMSB = False\nElementDataFile = vol.raw\n";
  return dir + "/vol.mhd";
}

// The three viewpoints (volume radius 1): along -y, oblique, and close to the
// volume on the diagonal through the centre, where the bricks meet in one
// corner of the brick grid and the visibility order is hardest.
const std::vector<std::string> kEyes = {"--eye", "0", "-3.5", "0", "--eye", "2.1",  "-2.5",
                                        "1.4",   "--eye", "1.3", "1.15", "1.05"};
constexpr int kFrames = 3;

std::string writeConfig(const std::string& dir, const std::string& mode, const std::string& framebuffer,
                        unsigned width, unsigned height, unsigned slices) {
  std::ofstream cfg(dir + "/aura.cfg");
  cfg << "<Aura>\n"
      << "  <Display width=\"" << width << "\" height=\"" << height << "\" output=\"" << dir
      << "/reference/frame_%04d.png\"/>\n"
      << "  <Server timeoutMs=\"8000\" forward=\"tree\"/>\n"
      << "  <Renderer slices=\"" << slices << "\" framebuffer=\"" << framebuffer << "\"/>\n"
      << "  <SortLast mode=\"" << mode << "\" order=\"bsp\"/>\n"
      << "  <Viewport type=\"remote\"><Processor name=\"transmit\"/></Viewport>\n"
         "  <Viewport type=\"slave\"><Processor name=\"receive\"/><Processor name=\"forward\"/>"
         "<Processor name=\"sort_last\"/><Processor name=\"opengl\"/><Processor name=\"send_buffer\"/></Viewport>\n"
         "</Aura>\n";
  return dir + "/aura.cfg";
}

Image frame(const std::string& dir, int f) {
  char name[32];
  std::snprintf(name, sizeof name, "/frame_%04d.png", f);
  return Image::ReadPng(dir + name);
}

struct Case {
  std::string mode;
  int ranks;
  std::string framebuffer;
  std::string volume;  // empty: the synthetic volume
  std::string tf = "grayscale";
  unsigned width = 96, height = 80, slices = 48;
};

// Renders the whole volume in one process (the reference), then the same
// frames through n ranks and the display, and compares them.
void checkOracle(const Case& c) {
  const std::string dir = test::TempDir("SortLastOracle-" + c.mode + "-" + std::to_string(c.ranks) + "-" +
                                        c.framebuffer + (c.volume.empty() ? "" : "-ct"));
  const std::string cfg = writeConfig(dir, c.mode, c.framebuffer, c.width, c.height, c.slices);
  const std::string volume = c.volume.empty() ? writeVolume(dir) : c.volume;
  std::vector<std::string> app = {"aura-volume", "--volume", volume, "--tf", c.tf, "--frames",
                                  std::to_string(kFrames)};
  app.insert(app.end(), kEyes.begin(), kEyes.end());

  std::vector<std::string> single = app;
  single[0] = test::Program("aura-volume");
  single.insert(single.end(), {"--config", cfg});
  test::Process reference(single, dir + "/reference.log");
  ASSERT_EQ(reference.Wait(60), 0) << reference.Log();

  std::vector<std::string> launch = {test::Program("aura-launch"), "-n", std::to_string(c.ranks), "--config", cfg,
                                     "--display", "--out", dir + "/sortlast", "--"};
  launch.insert(launch.end(), app.begin(), app.end());
  test::Process run(launch, dir + "/sortlast.log");
  ASSERT_EQ(run.Wait(120), 0) << run.Log();

  const bool wide = c.framebuffer == "rgba32f";
  for (int f = 0; f < kFrames; ++f) {
    SCOPED_TRACE("viewpoint " + std::to_string(f));
    const Image whole = frame(dir + "/reference", f);
    const Image composited = frame(dir + "/sortlast", f);
    ASSERT_EQ(composited.GetFormat(), wide ? Image::Format::RGBA32F : Image::Format::RGBA8);
    unsigned covered = 0;
    for (unsigned y = 0; y < whole.Height(); ++y)
      for (unsigned x = 0; x < whole.Width(); ++x) covered += whole.At(x, y).a > 0.05f;
    EXPECT_GT(covered, whole.Width() * whole.Height() / 10) << "the reference frame is almost empty";
    const test::ImageDiff d = test::Compare(composited, whole);
    const auto at = [&](const Image& image) {
      const Color v = image.At(d.x, d.y);
      return "(" + std::to_string(v.r) + ", " + std::to_string(v.g) + ", " + std::to_string(v.b) + ", " +
             std::to_string(v.a) + ")";
    };
    const std::string where = d.Where() + ": " + at(composited) + " against " + at(whole);
    if (wide) {
      EXPECT_LE(d.max, 1e-4) << where;
    } else {
      EXPECT_LE(d.max, 4.0 / 255) << where;
      EXPECT_LE(d.mean, 0.5 / 255) << where;
    }
  }
}

using Param = std::tuple<std::string, int, std::string>;
class SortLastOracle : public ::testing::TestWithParam<Param> {};

TEST_P(SortLastOracle, nRanksCompositeToTheOneRankImage) {
  const auto& [mode, ranks, framebuffer] = GetParam();
  checkOracle(Case{mode, ranks, framebuffer, ""});
}

INSTANTIATE_TEST_SUITE_P(EveryModeAndRankCount, SortLastOracle,
                         ::testing::Combine(::testing::Values("normal", "binaryswap", "directsend", "pipeline"),
                                            ::testing::Values(1, 2, 3, 4, 5, 8),
                                            ::testing::Values("rgba8", "rgba32f")),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param)) + "_" +
                                  std::get<2>(info.param);
                         });

// The CT head at 256x256 with 4 ranks, every mode.
class SortLastOracleCt : public ::testing::TestWithParam<std::string> {};

TEST_P(SortLastOracleCt, theCtHeadOnFourRanksEqualsOneRank) {
  AURA_REQUIRE_DATA(ct, "ct-head.mhd");
  checkOracle(Case{GetParam(), 4, "rgba8", ct, "ct-bone", 256, 256, 128});
}

INSTANTIATE_TEST_SUITE_P(EveryMode, SortLastOracleCt,
                         ::testing::Values("normal", "binaryswap", "directsend", "pipeline"));

}  // namespace
}  // namespace aura
