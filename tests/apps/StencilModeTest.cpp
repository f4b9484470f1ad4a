// Stencil mode through the real processes on loopback (ARS, n slaves, the
// display server and the master): aura-volume --boxes, opaque boxes that
// hide each other, dealt out to the ranks by geometry; every rank sends
// colour and depth, the display keeps the nearest surface per pixel in GL.
// The display's frames for n ranks must equal the 1-rank frames byte for
// byte, and those the frames one process renders alone.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <set>

#include "aura/Image.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

constexpr int kFrames = 3;
constexpr unsigned kWidth = 96, kHeight = 80;
// Three viewpoints (scene radius 1), oblique so that the boxes overlap.
const std::vector<std::string> kEyes = {"--eye", "2.1", "-2.5", "1.4",  "--eye", "-1.8", "-2.2",
                                        "-1.9",  "--eye", "2.6", "1.3", "0.9"};

// The master's command line, after aura-launch's "--".
std::vector<std::string> app() {
  std::vector<std::string> a = {"aura-volume", "--boxes", "8", "--frames", std::to_string(kFrames)};
  a.insert(a.end(), kEyes.begin(), kEyes.end());
  return a;
}

std::string writeConfig(const std::string& dir) {
  std::ofstream cfg(dir + "/aura.cfg");
  cfg << "<Aura>\n"
      << "  <Display width=\"" << kWidth << "\" height=\"" << kHeight << "\" output=\"" << dir
      << "/alone/frame_%04d.png\"/>\n"
      << "  <Server timeoutMs=\"8000\" forward=\"tree\"/>\n"
         "  <SortLast mode=\"stencil\"/>\n"
         "  <Viewport type=\"remote\"><Processor name=\"transmit\"/></Viewport>\n"
         "  <Viewport type=\"slave\"><Processor name=\"receive\"/><Processor name=\"forward\"/>"
         "<Processor name=\"sort_last\"/><Processor name=\"opengl\"/><Processor name=\"send_buffer\"/></Viewport>\n"
         "</Aura>\n";
  return dir + "/aura.cfg";
}

// The scene rendered by aura-volume alone, into DIR/alone.
void renderAlone(const std::string& dir, const std::string& cfg) {
  std::vector<std::string> alone = app();
  alone[0] = test::Program("aura-volume");
  alone.insert(alone.end(), {"--config", cfg});
  test::Process p(alone, dir + "/alone.log");
  ASSERT_EQ(p.Wait(60), 0) << p.Log();
}

// n slaves and the display; frames in DIR/ranksN.
void renderOnRanks(const std::string& dir, const std::string& cfg, int n) {
  const std::string out = dir + "/ranks" + std::to_string(n);
  std::vector<std::string> launch = {test::Program("aura-launch"), "-n", std::to_string(n), "--config", cfg,
                                     "--display", "--out", out, "--"};
  const std::vector<std::string> a = app();
  launch.insert(launch.end(), a.begin(), a.end());
  test::Process p(launch, out + ".log");
  ASSERT_EQ(p.Wait(120), 0) << p.Log();
}

Image frame(const std::string& folder, int f) {
  char name[32];
  std::snprintf(name, sizeof name, "/frame_%04d.png", f);
  return Image::ReadPng(folder + name);
}

bool same(const Image& a, const Image& b) {
  return a.Width() == b.Width() && a.Height() == b.Height() && a.GetFormat() == b.GetFormat() &&
         std::memcmp(a.Data(), b.Data(), a.ByteSize()) == 0;
}

TEST(StencilMode, oneRankThroughTheDisplayEqualsTheSceneRenderedAlone) {
  const std::string dir = test::TempDir("StencilMode-1");
  const std::string cfg = writeConfig(dir);
  renderAlone(dir, cfg);
  renderOnRanks(dir, cfg, 1);
  for (int f = 0; f < kFrames; ++f) {
    const Image one = frame(dir + "/ranks1", f);
    EXPECT_TRUE(same(one, frame(dir + "/alone", f))) << "frame " << f;
    // The boxes cover much of the frame in many shades (they overlap).
    std::set<std::uint32_t> colours;
    unsigned covered = 0;
    for (std::size_t i = 0; i < one.ByteSize(); i += 4) {
      std::uint32_t c;
      std::memcpy(&c, one.Data() + i, 4);
      covered += c != 0;
      colours.insert(c);
    }
    EXPECT_GT(covered, kWidth * kHeight / 5) << "frame " << f;
    EXPECT_GT(colours.size(), 8u) << "frame " << f;
  }
}

class StencilModeRanks : public ::testing::TestWithParam<int> {};

TEST_P(StencilModeRanks, nRanksEqualOneRankExactly) {
  const int n = GetParam();
  const std::string dir = test::TempDir("StencilMode-" + std::to_string(n));
  const std::string cfg = writeConfig(dir);
  renderOnRanks(dir, cfg, 1);
  renderOnRanks(dir, cfg, n);
  for (int f = 0; f < kFrames; ++f)
    EXPECT_TRUE(same(frame(dir + "/ranks" + std::to_string(n), f), frame(dir + "/ranks1", f)))
        << n << " ranks, frame " << f;
}

INSTANTIATE_TEST_SUITE_P(RankCounts, StencilModeRanks, ::testing::Values(2, 3, 4, 5, 8));

}  // namespace
}  // namespace aura
