#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "aura/Error.h"
#include "aura/Shape.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/scene/Sampling.h"

namespace aura {
namespace {

TEST(Sampling, volumeBoxKeepsTheScansAspectRatio) {
  // The CT head: 256 x 256 x 108 voxels, 1 x 1 x 1.5 mm: 256 x 256 x 162 mm.
  Texture ct(Texture::Format::R16, 256, 256, 108);
  ct.SetSpacing({1.0f, 1.0f, 1.5f});
  const Box box = VolumeBox(ct, 2.0f);
  EXPECT_EQ(box.Size(), glm::vec3(2.0f, 2.0f, 2.0f * 162.0f / 256.0f));
  EXPECT_EQ(box.min, -box.max);
  EXPECT_THROW(VolumeBox(ct, 0.0f), UsageError);
}

TEST(Sampling, theSampleDistanceComesFromTheVoxelSpacingAndTheSamplingRate) {
  VolumeCube cube(Box(-1, -1, -0.5f, 1, 1, 0.5f));
  const glm::uvec3 size(64, 32, 16);  // voxels of 2/64, 2/32 and 1/16
  EXPECT_FLOAT_EQ(VoxelSpacingOf(cube, size), 2.0f / 64.0f);
  EXPECT_FLOAT_EQ(SampleDistanceOf(cube, size, {1.0f, 0}), 2.0f / 64.0f);
  EXPECT_FLOAT_EQ(SampleDistanceOf(cube, size, {4.0f, 0}), 0.5f / 64.0f);
  // <Renderer slices> overrides: that many samples across the diagonal.
  EXPECT_FLOAT_EQ(SampleDistanceOf(cube, size, {4.0f, 300}), 3.0f / 300.0f);
  // So does the cube's own, and its voxel spacing (what bricks set).
  cube.SetVoxelSpacing(0.1f);
  EXPECT_FLOAT_EQ(SampleDistanceOf(cube, size, {2.0f, 0}), 0.05f);
  cube.SetSampleDistance(0.01f);
  EXPECT_FLOAT_EQ(SampleDistanceOf(cube, size, {2.0f, 300}), 0.01f);
  EXPECT_THROW(cube.SetSampleDistance(-1.0f), UsageError);
}

TEST(Sampling, aCroppedTextureBoxKeepsTheVoxelSpacing) {
  // A brick: half the box over the texels that half of the texture holds.
  VolumeCube cube(Box(0, -1, -1, 1, 1, 1));
  cube.SetTextureBox(Box(0.25f, 0, 0, 0.75f, 1, 1));  // of a 40-wide crop: 20 voxels over 1 unit
  EXPECT_FLOAT_EQ(VoxelSpacingOf(cube, {40, 20, 20}), 1.0f / 20.0f);
}

TEST(Sampling, theOpacityUnitIsTheTransferFunctionsOrTheVoxelSpacing) {
  VolumeCube cube(Box(-1, -1, -1, 1, 1, 1));
  TransferFunction tf;
  EXPECT_FLOAT_EQ(OpacityUnitOf(tf, cube, {100, 100, 100}, 1.0f), 0.02f);
  tf.SetOpacityUnit(0.5f);  // world units: under a model that doubles, 0.25 object units
  EXPECT_FLOAT_EQ(OpacityUnitOf(tf, cube, {100, 100, 100}, ModelScale(glm::scale(glm::mat4(1.0f), glm::vec3(2.0f)))),
                  0.25f);
  EXPECT_THROW(tf.SetOpacityUnit(NAN), UsageError);
}

}  // namespace
}  // namespace aura
