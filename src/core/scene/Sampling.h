// Where a volume's samples lie and how much each weighs: the sample
// distance, the voxel spacing and the opacity unit, resolved from the scene
// and the renderer's settings the same way on every rank (docs/rendering.md).
#pragma once

#include <glm/glm.hpp>

namespace aura {

class TransferFunction;
class VolumeCube;

// The renderer's quality knobs (<Renderer sampling> and <Renderer slices>).
struct SamplingSettings {
  float sampling = 1.0f;  // samples per voxel spacing
  unsigned slices = 0;    // > 0: this many samples across the box diagonal instead
};

// The cube's smallest voxel spacing in object units: VoxelSpacing() when
// set, else per axis Box side / (TextureBox side x texture size).
float VoxelSpacingOf(const VolumeCube& cube, glm::uvec3 textureSize);

// The distance between samples in object units: SampleDistance() when set,
// else the box diagonal / settings.slices when set, else VoxelSpacingOf() /
// settings.sampling.
float SampleDistanceOf(const VolumeCube& cube, glm::uvec3 textureSize, const SamplingSettings& settings);

// The transfer function's opacity unit in object units: its OpacityUnit()
// (a world distance, divided by the model's scale) when set, else
// VoxelSpacingOf().
float OpacityUnitOf(const TransferFunction& tf, const VolumeCube& cube, glm::uvec3 textureSize, float modelScale);

// The side, in voxels, of the blocks that empty-space skipping classifies
// for a texture of `size`: the smallest of 2, 4, 8, ... that keeps the grid
// within 2^21 blocks. Fine blocks leave fewer transparent samples around
// surfaces (on llvmpipe 2^3 renders the CT head 1.36x as fast as 8^3); the
// cap bounds the grid's memory (8 bytes of range and 1 of radius a block).
unsigned SkipBlockSide(glm::uvec3 size);

// The length that object-space distances get in world space under model:
// the smallest of its axes' scales (exact for uniform scaling).
float ModelScale(const glm::mat4& model);

}  // namespace aura
