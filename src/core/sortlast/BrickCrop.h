// Sort-last cropping: cut a volume (its VolumeCube and 3D texture) down to
// the brick one rank renders, so that the bricks rendered separately and
// composited back to front reproduce the whole render.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <vector>

#include "aura/Fwd.h"
#include "aura/Math.h"
#include "aura/Shape.h"
#include "aura/TransferFunction.h"
#include "core/scene/Sampling.h"
#include "core/sortlast/Decomposition.h"

namespace aura {

// The object-space box that the whole texture's voxel grid spans: texture
// coordinates [0, 1]^3 mapped through the cube's Box and TextureBox. It is the
// cube's Box when the TextureBox is [0, 1]^3; on an axis where the TextureBox
// is reversed, its min is greater than its max.
Box GridBox(const VolumeCube& whole);

// How one brick is drawn: `box` is the part of the whole Box whose voxel
// coordinate lies in the brick's voxels [lo, hi) (empty only if the whole
// TextureBox leaves those voxels out); `cropLo`/`cropHi` are the texels kept:
// [lo - 1, hi + 1) on inner faces, [lo, hi) on the volume's outer faces;
// `textureBox` keeps every object point at the voxel coordinate it has in the
// whole volume: texcoord = (voxel coordinate - cropLo) / (cropHi - cropLo).
struct BrickView {
  Box box;
  Box textureBox;
  glm::uvec3 cropLo{0u}, cropHi{0u};
};

BrickView ViewOfBrick(const VolumeCube& whole, glm::uvec3 textureSize, const Brick& brick, unsigned ghost = 1);

// The ghost voxels a brick needs beyond its inner faces so that its samples
// read what the whole volume's would: 2 + ceil(sample distance / voxel
// spacing). Trilinear filtering reads one voxel past a point; a sample's
// gradient reads a voxel either side of it, and its segment's far end lies
// a sample distance on (ray casting; slicing's lies distance / cos on, which
// the extra voxel covers for rays up to about 55 degrees off the view axis
// at sampling 1).
unsigned GhostVoxels(const VolumeCube& whole, glm::uvec3 textureSize, const SamplingSettings& settings);
std::shared_ptr<Texture> CropToBrick(const Texture& whole, const BrickView& view);  // keeps the whole's Id

// <SortLast balance>: where the k-d cuts go. Off: equal voxel counts
// (Decompose(size, ...)); Voxels, Blocks: equal work under the volume's
// transfer function (Decompose(VoxelWork, ...)) counted by voxel or block.
enum class Balance { Off, Voxels, Blocks };

// Balanced cuts are made again when a transfer function change would leave
// the slowest brick this much above the mean (PredictedImbalance).
constexpr double kRebalanceAbove = 1.05;

// The cuts a brick was made with: the tree, the whole texture it was cut
// from (for cropping again when the cuts move; none with balance off) and
// the transfer function whose work they divide (none: even cuts).
struct BrickCuts {
  KdTree tree;
  std::shared_ptr<const Texture> whole;
  std::optional<TransferFunction> balancedFor;
};

// The VolumeCube that CropSceneToBrick puts in place of a whole one. It
// remembers the whole cube and the cropped texture it was made for, so that
// cropping again is recognised and never cuts a brick out of a brick.
class BrickVolumeCube : public VolumeCube {
 public:
  // Samples as whole does under settings: the whole's sample distance and
  // voxel spacing are set on the brick explicitly.
  BrickVolumeCube(const VolumeCube& whole, const BrickView& view, unsigned rank, unsigned worldSize,
                  glm::uvec3 wholeTextureSize, const std::shared_ptr<Texture>& cropped,
                  const SamplingSettings& settings, BrickCuts cuts);

  VolumeCube Whole() const;  // the cube it replaced
  glm::uvec3 WholeTextureSize() const { return wholeTextureSize_; }
  unsigned Rank() const { return rank_; }
  unsigned WorldSize() const { return worldSize_; }
  bool IsCroppedTexture(const std::shared_ptr<Texture>& texture) const;  // the one made with this cube
  const BrickCuts& Cuts() const { return cuts_; }
  void SetCuts(BrickCuts cuts) { cuts_ = std::move(cuts); }  // cuts that leave this rank's brick as it is

 private:
  Box wholeBox_, wholeTextureBox_;
  float wholeSampleDistance_, wholeVoxelSpacing_;
  glm::uvec3 wholeTextureSize_;
  unsigned rank_, worldSize_;
  std::weak_ptr<Texture> cropped_;
  BrickCuts cuts_;
};

// One volume of the scene as CropSceneToBrick left it.
struct CroppedVolume {
  Geometry* geometry = nullptr;
  glm::mat4 world{1.0f};  // the geometry's world matrix when cropped
  Box gridBox;            // GridBox() of the whole cube: give it to BackToFront()
  KdTree tree;            // of the whole texture, identical on every rank
  Brick brick;            // this rank's
  BrickView view;
};

// Cuts every volume of the scene (a Geometry with one VolumeCube shape whose
// Appearance's first texture is 3D) down to brick `rank` of Decompose(texture
// size, texture spacing, worldSize), or with Balance::Voxels and a transfer
// function in the Appearance of Decompose(VoxelWork(texture, tf), texture
// spacing, worldSize): the texture is replaced by
// CropToBrick()'s (with GhostVoxels()), the shape by a BrickVolumeCube with
// the brick's Box and TextureBox and the whole cube's sample distance and
// voxel spacing under settings (distances that every brick must share).
// Returns the volumes in traversal order.
//
// Safe to call again at any time (e.g. every frame, or after each scene
// update from the master): a volume whose shape is a BrickVolumeCube for this
// rank and world size that still holds its cropped texture is left as it is;
// one whose texture was replaced (a new revision from the master swapped in
// its place) is cropped again from the new texture with the remembered whole
// cube; a fresh whole VolumeCube is cropped. Balanced, a transfer function
// unlike the one the cuts were made for moves the cuts when the predicted
// imbalance under it exceeds kRebalanceAbove, and a rank whose brick moved
// crops again from the whole texture: every rank sees the same transfer
// functions on the same frames, so every rank moves on the same frame.
// The caller must not share an
// Appearance between geometries. Throws UsageError when a geometry holds
// several VolumeCubes, when a brick cube holds its texture for another rank
// or world size, or when Decompose() does.
std::vector<CroppedVolume> CropSceneToBrick(Scene& scene, unsigned rank, unsigned worldSize,
                                            const SamplingSettings& settings, Balance balance = Balance::Off);

}  // namespace aura
