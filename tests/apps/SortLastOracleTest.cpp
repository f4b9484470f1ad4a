// The correctness oracle of sort-last rendering, through the real processes
// on loopback (ARS, n slaves, the display server and the master): for every
// compositing mode, rank count, framebuffer format and three viewpoints, the
// display's final frame equals the frame one process renders from the whole
// volume, within the tolerances of support/SortLastOracle.h.
#include <gtest/gtest.h>

#include <tuple>

#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Volume.h"
#include "core/sortlast/Decomposition.h"
#include "core/sortlast/VoxelWork.h"
#include "support/SortLastOracle.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

// Renders the whole volume in one process (the reference), then the same
// frames through n ranks and the display, and compares them.
void checkOracle(const test::VolumeOracle& o, int ranks) {
  const std::string dir = test::TempDir("SortLastOracle-" + o.method + "-" + o.mode + "-" + std::to_string(ranks) +
                                        "-" + o.framebuffer + (o.volume.empty() ? "" : "-ct") +
                                        (o.premultiplied ? "" : "-straight") + "-" + o.sparse + "-" + o.compress +
                                        (o.lopsided ? "-lopsided-" : "-") + o.balance + "-" + o.transport +
                                        (o.overlap ? "-overlap" : ""));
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

// compress="auto": each message dense or LZ4 as its link's measured rate
// says (on loopback mostly dense, after each link's first, compressed,
// message), with the marker between slaves and either message type to the
// display; normal mode decides on the display link alone.
class SortLastOracleAuto : public ::testing::TestWithParam<std::string> {};

TEST_P(SortLastOracleAuto, nRanksCompositeToTheOneRankImage) {
  test::VolumeOracle o;
  o.mode = GetParam();
  o.sparse = "rle";
  o.compress = "auto";
  checkOracle(o, 4);
}

INSTANTIATE_TEST_SUITE_P(TwoModes, SortLastOracleAuto, ::testing::Values("normal", "binaryswap"));

// overlap="on": each slave composites frame N on its own thread while it
// renders frame N+1; every mode, on 3 ranks (binary swap folds one).
class SortLastOracleOverlap : public ::testing::TestWithParam<std::string> {};

TEST_P(SortLastOracleOverlap, nRanksCompositeToTheOneRankImage) {
  test::VolumeOracle o;
  o.mode = GetParam();
  o.overlap = true;
  checkOracle(o, 3);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, SortLastOracleOverlap,
                         ::testing::Values("normal", "binaryswap", "directsend", "pipeline"));

// Balanced cuts (the default, <SortLast balance="voxels">) on a volume whose
// content lies in 20 of its 48 x layers, so that the cuts move far from the
// even ones; and the even cuts (balance="off") on it for comparison.
using BalanceParam = std::tuple<std::string, int, std::string>;
class SortLastOracleLopsided : public ::testing::TestWithParam<BalanceParam> {};

TEST_P(SortLastOracleLopsided, nRanksCompositeToTheOneRankImage) {
  test::VolumeOracle o;
  o.mode = std::get<0>(GetParam());
  o.lopsided = true;
  o.balance = std::get<2>(GetParam());
  const int ranks = std::get<1>(GetParam());
  if (o.balance == "voxels" && ranks > 1) {
    // The ranks cut where the work is, not where the voxels are.
    const std::string dir = test::TempDir("SortLastOracle-lopsided-volume-" + std::to_string(ranks));
    const auto texture = LoadTexture(test::WriteSyntheticVolume(dir, true));
    const VoxelWork work(*texture, TransferFunctionPreset(o.tf));
    const KdTree even = Decompose(texture->Size(), texture->Spacing(), unsigned(ranks));
    const KdTree balanced = Decompose(work, texture->Spacing(), unsigned(ranks));
    EXPECT_NE(balanced.Bricks(), even.Bricks());
    EXPECT_LT(PredictedImbalance(balanced, work), PredictedImbalance(even, work));
  }
  checkOracle(o, ranks);
}

std::string lopsidedName(const ::testing::TestParamInfo<BalanceParam>& info) {
  return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param)) + "_" + std::get<2>(info.param);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, SortLastOracleLopsided,
                         ::testing::Combine(::testing::Values("normal", "binaryswap", "directsend", "pipeline"),
                                            ::testing::Values(1, 2, 3, 4, 5, 8), ::testing::Values("voxels")),
                         lopsidedName);
INSTANTIATE_TEST_SUITE_P(EvenCuts, SortLastOracleLopsided,
                         ::testing::Combine(::testing::Values("binaryswap"), ::testing::Values(3, 8),
                                            ::testing::Values("off")),
                         lopsidedName);

// The slaves under mpirun, compositing over MPI (transport="mpi"): every
// mode at n = 1..4, the same frames as over TCP.
class SortLastOracleMpi : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(SortLastOracleMpi, nRanksCompositeToTheOneRankImage) {
  if (!AURA_WITH_MPI) GTEST_SKIP() << "built without MPI (AURA_WITH_MPI=OFF)";
  test::VolumeOracle o;
  o.mode = std::get<0>(GetParam());
  o.transport = "mpi";
  checkOracle(o, std::get<1>(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(EveryMode, SortLastOracleMpi,
                         ::testing::Combine(::testing::Values("normal", "binaryswap", "directsend", "pipeline"),
                                            ::testing::Values(1, 2, 3, 4)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param));
                         });

// transport="mpi" with slaves that mpirun did not start: each slave stops
// before it registers, saying why (or, built without MPI, that it is not).
TEST(SortLastTransportMpi, withoutMpirunIsAnErrorNamingIt) {
  test::VolumeOracle o;
  o.mode = "binaryswap";
  o.transport = "mpi";
  const std::string dir = test::TempDir("SortLastOracle-mpi-without-mpirun");
  const test::OracleScene scene = test::WriteVolumeScene(dir, o);
  std::vector<std::string> launch = {test::Program("aura-launch"), "-n", "2", "--config", scene.config,
                                     "--display", "--out", dir + "/out", "--"};
  launch.insert(launch.end(), scene.app.begin(), scene.app.end());
  test::Process p(launch, dir + "/launch.log");
  EXPECT_NE(p.Wait(60), 0) << p.Log();
  EXPECT_NE(p.Log().find(AURA_WITH_MPI ? "not started by mpirun" : "built without MPI"), std::string::npos)
      << p.Log();
}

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
