// Stencil mode through the real processes on loopback (ARS, n slaves, the
// display server and the master): aura-volume --boxes, opaque boxes that
// hide each other, dealt out to the ranks by geometry; every rank sends
// colour and depth, the display keeps the nearest surface per pixel in GL.
// The display's frames for n ranks must equal the 1-rank frames byte for
// byte, and those the frames one process renders alone
// (support/SortLastOracle.h has the scene).
#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "support/SortLastOracle.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

TEST(StencilMode, oneRankThroughTheDisplayEqualsTheSceneRenderedAlone) {
  const test::OracleScene scene = test::WriteStencilScene(test::TempDir("StencilMode-1"));
  ASSERT_NO_FATAL_FAILURE(test::RenderReference(scene));
  ASSERT_NO_FATAL_FAILURE(test::RenderOnRanks(scene, 1, "ranks1"));
  test::ExpectMatchesReference(scene, scene.dir + "/ranks1");
  for (int f = 0; f < test::kOracleFrames; ++f) {
    const Image one = test::OracleFrame(scene.dir + "/ranks1", f);
    // The boxes cover much of the frame in many shades (they overlap).
    std::set<std::uint32_t> colours;
    unsigned covered = 0;
    for (std::size_t i = 0; i < one.ByteSize(); i += 4) {
      std::uint32_t c;
      std::memcpy(&c, one.Data() + i, 4);
      covered += c != 0;
      colours.insert(c);
    }
    EXPECT_GT(covered, one.Width() * one.Height() / 5) << "frame " << f;
    EXPECT_GT(colours.size(), 8u) << "frame " << f;
  }
}

class StencilModeRanks : public ::testing::TestWithParam<int> {};

TEST_P(StencilModeRanks, nRanksEqualOneRankExactly) {
  const int n = GetParam();
  const test::OracleScene scene = test::WriteStencilScene(test::TempDir("StencilMode-" + std::to_string(n)));
  ASSERT_NO_FATAL_FAILURE(test::RenderOnRanks(scene, 1, "ranks1"));
  ASSERT_NO_FATAL_FAILURE(test::RenderOnRanks(scene, n, "ranks" + std::to_string(n)));
  test::ExpectMatchesReference(scene, scene.dir + "/ranks" + std::to_string(n), scene.dir + "/ranks1");
}

INSTANTIATE_TEST_SUITE_P(RankCounts, StencilModeRanks, ::testing::Values(2, 3, 4, 5, 8));

}  // namespace
}  // namespace aura
