// The correctness oracle of sort-last rendering, through the real processes
// on loopback (ARS, n slaves, the display server and the master): for every
// compositing mode, rank count, framebuffer format and three viewpoints, the
// display's final frame equals the frame one process renders from the whole
// volume, within the tolerances of support/SortLastOracle.h.
#include <gtest/gtest.h>

#include <tuple>

#include "support/SortLastOracle.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

// Renders the whole volume in one process (the reference), then the same
// frames through n ranks and the display, and compares them.
void checkOracle(const test::VolumeOracle& o, int ranks) {
  const std::string dir = test::TempDir("SortLastOracle-" + o.method + "-" + o.mode + "-" + std::to_string(ranks) +
                                        "-" + o.framebuffer + (o.volume.empty() ? "" : "-ct") +
                                        (o.premultiplied ? "" : "-straight") + "-" + o.sparse + "-" + o.compress);
  const test::OracleScene scene = test::WriteVolumeScene(dir, o);
  ASSERT_NO_FATAL_FAILURE(test::RenderReference(scene));
  ASSERT_NO_FATAL_FAILURE(test::RenderOnRanks(scene, ranks, "sortlast"));
  test::ExpectMatchesReference(scene, dir + "/sortlast");
}

using Param = std::tuple<std::string, std::string, int, std::string>;
class SortLastOracle : public ::testing::TestWithParam<Param> {};

TEST_P(SortLastOracle, nRanksCompositeToTheOneRankImage) {
  const auto& [method, mode, ranks, framebuffer] = GetParam();
  test::VolumeOracle o;
  o.method = method;
  o.mode = mode;
  o.framebuffer = framebuffer;
  checkOracle(o, ranks);
}

std::string oracleName(const ::testing::TestParamInfo<Param>& info) {
  return std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_" + std::to_string(std::get<2>(info.param)) +
         "_" + std::get<3>(info.param);
}

// Ray casting, the default, in every mode, rank count and format.
INSTANTIATE_TEST_SUITE_P(Raycast, SortLastOracle,
                         ::testing::Combine(::testing::Values("raycast"),
                                            ::testing::Values("normal", "binaryswap", "directsend", "pipeline"),
                                            ::testing::Values(1, 2, 3, 4, 5, 8),
                                            ::testing::Values("rgba8", "rgba32f")),
                         oracleName);
// Slicing in every mode at the rank counts that split unevenly, in float
// (its brick-level oracle, BrickRenderOracleTest, covers every n and format).
INSTANTIATE_TEST_SUITE_P(Slicing, SortLastOracle,
                         ::testing::Combine(::testing::Values("slicing"),
                                            ::testing::Values("normal", "binaryswap", "directsend", "pipeline"),
                                            ::testing::Values(3, 5, 8), ::testing::Values("rgba32f")),
                         oracleName);

// Straight alpha (premultiplied="off"): the slaves composite straight colour
// and the display converts back, so the frames meet the same tolerances.
class SortLastOracleStraight : public ::testing::TestWithParam<Param> {};

TEST_P(SortLastOracleStraight, nRanksCompositeToTheOneRankImage) {
  const auto& [method, mode, ranks, framebuffer] = GetParam();
  test::VolumeOracle o;
  o.method = method;
  o.mode = mode;
  o.framebuffer = framebuffer;
  o.premultiplied = false;
  checkOracle(o, ranks);
}

INSTANTIATE_TEST_SUITE_P(Raycast, SortLastOracleStraight,
                         ::testing::Combine(::testing::Values("raycast"),
                                            ::testing::Values("normal", "binaryswap", "directsend", "pipeline"),
                                            ::testing::Values(4), ::testing::Values("rgba8", "rgba32f")),
                         oracleName);

// LZ4 on the dense and on the rle pixel messages and the display's tiles
// (compress="lz4"), every mode on 4 ranks.
class SortLastOracleLz4 : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(SortLastOracleLz4, nRanksCompositeToTheOneRankImage) {
  test::VolumeOracle o;
  o.mode = std::get<0>(GetParam());
  o.sparse = std::get<1>(GetParam());
  o.compress = "lz4";
  checkOracle(o, 4);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, SortLastOracleLz4,
                         ::testing::Combine(::testing::Values("normal", "binaryswap", "directsend", "pipeline"),
                                            ::testing::Values("off", "rle")),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

// The CT head at 256x256 with 4 ranks, every mode.
class SortLastOracleCt : public ::testing::TestWithParam<std::string> {};

TEST_P(SortLastOracleCt, theCtHeadOnFourRanksEqualsOneRank) {
  AURA_REQUIRE_DATA(ct, "ct-head.mhd");
  checkOracle(test::VolumeOracle{GetParam(), "rgba8", ct, "ct-bone", 256, 256, 0}, 4);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, SortLastOracleCt,
                         ::testing::Values("normal", "binaryswap", "directsend", "pipeline"));

// Where the seams showed: the CT head on four ranks in straight alpha.
TEST(SortLastOracleCtStraight, theCtHeadOnFourRanksEqualsOneRank) {
  AURA_REQUIRE_DATA(ct, "ct-head.mhd");
  test::VolumeOracle o{"binaryswap", "rgba8", ct, "ct-bone", 256, 256, 0};
  o.premultiplied = false;
  checkOracle(o, 4);
}

}  // namespace
}  // namespace aura
