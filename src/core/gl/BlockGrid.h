// The value range of every block of a 3D texture, for empty-space skipping:
// a block whose whole range the transfer function leaves clear contributes
// nothing, so rays jump over it (docs/rendering.md).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace aura {

class Texture;

class BlockGrid {
 public:
  // The min and max normalized value (what the shaders sample) of each
  // block of `side`^3 voxels (SkipBlockSide() of the texture's size by
  // default), over its voxels and one more on every side: trilinear
  // filtering anywhere in the block reads only those.
  explicit BlockGrid(const Texture& texture);
  BlockGrid(const Texture& texture, unsigned side);

  unsigned Side() const { return side_; }    // voxels per block side
  glm::uvec3 Size() const { return size_; }  // blocks per axis

  // One byte per block, x fastest: 0 where the table may show something in
  // the block, else its skip radius r: every block within Chebyshev
  // distance r - 1 (a cube of 2r - 1 blocks a side) is clear, so a ray may
  // jump to where it leaves that cube, not only the block (up to 255;
  // blocks past the grid's edge count as clear). A block is clear when
  // every entry of the table that a value in its range can reach (entry =
  // value x (n - 1), with a one-entry margin for filtering and rounding)
  // has alpha 0.
  std::vector<std::uint8_t> Classify(const std::vector<float>& alphas) const;

 private:
  unsigned side_ = 0;
  glm::uvec3 size_{0};
  std::vector<glm::vec2> ranges_;  // min, max per block
};

}  // namespace aura
