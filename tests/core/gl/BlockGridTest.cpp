#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "aura/Texture.h"
#include "core/gl/BlockGrid.h"
#include "core/scene/Sampling.h"

namespace aura {
namespace {

TEST(BlockGrid, blocksAreAsFineAsTheCapOnTheirCountAllows) {
  EXPECT_EQ(SkipBlockSide({256, 256, 108}), 2u);  // the CT head: 128 x 128 x 54 blocks
  EXPECT_EQ(SkipBlockSide({1, 1, 1}), 2u);
  EXPECT_EQ(SkipBlockSide({256, 256, 256}), 2u);  // 2^21 blocks, the cap
  EXPECT_EQ(SkipBlockSide({256, 256, 257}), 4u);
  EXPECT_EQ(SkipBlockSide({512, 512, 512}), 4u);
  EXPECT_EQ(SkipBlockSide({2048, 2048, 2048}), 16u);
  const Texture texture(Texture::Format::R8, 20, 9, 3);
  const BlockGrid grid(texture);
  EXPECT_EQ(grid.Side(), 2u);
  EXPECT_EQ(grid.Size(), glm::uvec3(10, 5, 2));
}

TEST(BlockGrid, blocksCoverTheirVoxelsAndOneMoreOnEverySide) {
  // 20 x 9 x 3 voxels: 3 x 2 x 1 blocks. One bright voxel at x = 8, in block 1,
  // next to block 0's last voxel (7): block 0 reads it through filtering too.
  Texture texture(Texture::Format::R8, 20, 9, 3);
  texture.Pixel(Color(1.0f), 8, 4, 1);
  const BlockGrid grid(texture, 8);
  EXPECT_EQ(grid.Size(), glm::uvec3(3, 2, 1));
  // A table whose entries above 0.5 are visible.
  std::vector<float> alphas(16, 0.0f);
  for (std::size_t i = 8; i < alphas.size(); ++i) alphas[i] = 0.5f;
  // Clear blocks hold their skip radius: here 1, a neighbour may show.
  const std::vector<std::uint8_t> radius = grid.Classify(alphas);
  ASSERT_EQ(radius.size(), 6u);
  EXPECT_EQ(radius[0], 0);  // x blocks 0 and 1 at y block 0 see the voxel
  EXPECT_EQ(radius[1], 0);
  EXPECT_EQ(radius[2], 1);  // block 2 (x 16..19, reads 15..19) does not
  EXPECT_EQ(radius[3], 1);  // y block 1 reads y 7..8: the voxel at y 4 is not there
  EXPECT_EQ(radius[4], 1);
  EXPECT_EQ(radius[5], 1);
}

TEST(BlockGrid, aTableVisibleNearTheRangeKeepsTheBlock) {
  // Every value is 0.5: entry 0.5 x 15 = 7.5. The margin of one entry keeps
  // the block when entry 9 (one past 8) is visible, and clears it only when
  // everything from 6 to 9 is clear.
  Texture texture(Texture::Format::R16, 8, 8, 8);
  for (unsigned z = 0; z < 8; ++z)
    for (unsigned y = 0; y < 8; ++y)
      for (unsigned x = 0; x < 8; ++x) texture.Pixel(Color(0.5f), x, y, z);
  const BlockGrid grid(texture, 8);
  std::vector<float> alphas(16, 0.0f);
  alphas[9] = 0.1f;
  EXPECT_EQ(grid.Classify(alphas), std::vector<std::uint8_t>{0});
  alphas[9] = 0.0f;
  alphas[10] = 0.1f;
  // Clear, and nothing in the grid may show: the largest radius.
  EXPECT_EQ(grid.Classify(alphas), std::vector<std::uint8_t>{255});
}

TEST(BlockGrid, theSkipRadiusIsTheChebyshevDistanceToTheNearestBlockThatMayShow) {
  // 7^3 blocks; one bright voxel inside block (3, 3, 3), away from its
  // faces, so that only that block sees it.
  Texture texture(Texture::Format::R8, 56, 56, 56);
  texture.Pixel(Color(1.0f), 28, 28, 28);
  const BlockGrid grid(texture, 8);
  std::vector<float> alphas(16, 0.0f);
  alphas.back() = 0.5f;
  const std::vector<std::uint8_t> radius = grid.Classify(alphas);
  ASSERT_EQ(radius.size(), 343u);
  for (int z = 0; z < 7; ++z)
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 7; ++x) {
        const int expected = std::max({std::abs(x - 3), std::abs(y - 3), std::abs(z - 3)});
        EXPECT_EQ(radius[std::size_t((z * 7 + y) * 7 + x)], expected) << x << " " << y << " " << z;
      }
}

TEST(BlockGrid, theSkipRadiusMatchesABruteForceSearchOnScatteredVoxels) {
  // 12 x 10 x 8 blocks of 2^3, a few bright voxels: every clear block's
  // radius is its Chebyshev distance to the nearest block that may show.
  Texture texture(Texture::Format::R8, 24, 20, 16);
  std::srand(7);
  for (int i = 0; i < 6; ++i) texture.Pixel(Color(1.0f), std::rand() % 24, std::rand() % 20, std::rand() % 16);
  const BlockGrid grid(texture, 2);
  std::vector<float> alphas(16, 0.0f);
  alphas.back() = 0.5f;
  const std::vector<std::uint8_t> radius = grid.Classify(alphas);
  const glm::ivec3 n(grid.Size());
  const auto at = [&](int x, int y, int z) { return radius[std::size_t((z * n.y + y) * n.x + x)]; };
  int shown = 0;
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x) {
        if (at(x, y, z) == 0) {
          ++shown;
          continue;
        }
        int nearest = 255;
        for (int k = 0; k < n.z; ++k)
          for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i)
              if (at(i, j, k) == 0) nearest = std::min(nearest, std::max({std::abs(i - x), std::abs(j - y), std::abs(k - z)}));
        EXPECT_EQ(at(x, y, z), nearest) << x << " " << y << " " << z;
      }
  EXPECT_GT(shown, 6);  // each voxel is seen by the blocks around it
}

}  // namespace
}  // namespace aura
