#include "core/scene/Sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "aura/Error.h"
#include "aura/Shape.h"
#include "aura/TransferFunction.h"

namespace aura {

float VoxelSpacingOf(const VolumeCube& cube, glm::uvec3 textureSize) {
  if (cube.VoxelSpacing() > 0.0f) return cube.VoxelSpacing();
  const glm::vec3 box = cube.GetBox().Size();
  const glm::vec3 tex = glm::abs(cube.TextureBox().Size()) * glm::vec3(glm::max(textureSize, glm::uvec3(1)));
  float spacing = INFINITY;
  for (int a = 0; a < 3; ++a)
    if (tex[a] > 0.0f) spacing = std::min(spacing, box[a] / tex[a]);
  AURA_ASSERT(spacing > 0.0f && spacing < INFINITY,
              "aura::VoxelSpacingOf(): the cube's TextureBox has no extent");
  return spacing;
}

float SampleDistanceOf(const VolumeCube& cube, glm::uvec3 textureSize, const SamplingSettings& settings) {
  if (cube.SampleDistance() > 0.0f) return cube.SampleDistance();
  if (settings.slices > 0) return glm::length(cube.GetBox().Size()) / float(settings.slices);
  AURA_ASSERT(settings.sampling > 0.0f, "aura::SampleDistanceOf(): sampling must be positive");
  return VoxelSpacingOf(cube, textureSize) / settings.sampling;
}

float OpacityUnitOf(const TransferFunction& tf, const VolumeCube& cube, glm::uvec3 textureSize, float modelScale) {
  if (tf.OpacityUnit() > 0.0f) return tf.OpacityUnit() / modelScale;
  return VoxelSpacingOf(cube, textureSize);
}

unsigned SkipBlockSide(glm::uvec3 size) {
  constexpr std::uint64_t kMaxBlocks = std::uint64_t(1) << 21;
  unsigned side = 2;
  const auto blocks = [&](unsigned s) {
    const glm::u64vec3 n = (glm::u64vec3(size) + std::uint64_t(s - 1)) / std::uint64_t(s);
    return n.x * n.y * n.z;
  };
  while (blocks(side) > kMaxBlocks) side *= 2;
  return side;
}

float ModelScale(const glm::mat4& model) {
  return std::min({glm::length(glm::vec3(model[0])), glm::length(glm::vec3(model[1])),
                   glm::length(glm::vec3(model[2]))});
}

}  // namespace aura
