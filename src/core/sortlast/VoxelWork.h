// What each voxel costs a sort-last brick to render, 1 or 0: by voxel, 1
// where the transfer function gives the voxel's value an opacity above 0;
// by block, 1 for every voxel of a block that empty-space skipping samples
// (one that holds such a voxel, or has one within a voxel of it), since
// rays skip only whole clear blocks: blocks of SkipBlockSide() from the
// volume's origin, as BlockGrid (core/gl) makes them for the whole texture. Every rank holds the replicated volume
// and transfer function, so every rank counts the same numbers.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace aura {

class Texture;
class TransferFunction;

class VoxelWork {
 public:
  enum class Unit { Voxel, Block };
  // Opacity as the renderer looks it up: tf over the texture's ValueRange()
  // (or [0, 1] for a normalized tf) at the voxel's normalized value, to
  // 1/65535 of the range.
  VoxelWork(const Texture& volume, const TransferFunction& tf, Unit unit = Unit::Voxel);

  glm::uvec3 Size() const { return size_; }
  std::uint64_t In(glm::uvec3 lo, glm::uvec3 hi) const;  // the voxels [lo, hi) that cost
  // The work of each voxel layer of [lo, hi) across `axis`, from lo[axis] up.
  std::vector<std::uint64_t> Layers(glm::uvec3 lo, glm::uvec3 hi, unsigned axis) const;

 private:
  glm::uvec3 size_{0u};
  void spreadToBlocks();

  std::vector<std::uint8_t> opaque_;  // per voxel, x fastest
};

}  // namespace aura
