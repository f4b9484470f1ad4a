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
  const std::string dir = test::TempDir("SortLastOracle-" + o.mode + "-" + std::to_string(ranks) + "-" +
                                        o.framebuffer + (o.volume.empty() ? "" : "-ct"));
  const test::OracleScene scene = test::WriteVolumeScene(dir, o);
  ASSERT_NO_FATAL_FAILURE(test::RenderReference(scene));
  ASSERT_NO_FATAL_FAILURE(test::RenderOnRanks(scene, ranks, "sortlast"));
  test::ExpectMatchesReference(scene, dir + "/sortlast");
}

using Param = std::tuple<std::string, int, std::string>;
class SortLastOracle : public ::testing::TestWithParam<Param> {};

TEST_P(SortLastOracle, nRanksCompositeToTheOneRankImage) {
  const auto& [mode, ranks, framebuffer] = GetParam();
  test::VolumeOracle o;
  o.mode = mode;
  o.framebuffer = framebuffer;
  checkOracle(o, ranks);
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
  checkOracle(test::VolumeOracle{GetParam(), "rgba8", ct, "ct-bone", 256, 256, 128}, 4);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, SortLastOracleCt,
                         ::testing::Values("normal", "binaryswap", "directsend", "pipeline"));

}  // namespace
}  // namespace aura
