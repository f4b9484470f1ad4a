// Shapes: the geometry of a Geometry node.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "aura/Math.h"

namespace aura {
class Texture;
}

namespace aura {

class Shape {
 public:
  enum class Kind : std::uint8_t { VolumeCube, Mesh };
  virtual ~Shape() = default;
  virtual Kind GetKind() const = 0;
};

// A box filled by the first 3D texture of its Appearance. Box is the part of
// object space that is drawn; TextureBox holds the texture coordinates at
// Box.min and Box.max (default [0,1]^3), so a brick can draw a sub-box of a
// cropped texture. Samples lie at global positions: multiples of the sample
// distance along every ray (ray casting) or on planes at multiples of it
// (slicing), the same for every brick of a volume. A sample inside
// [Box.min, Box.max) belongs to this shape (half-open, so neighbouring bricks
// share no sample). docs/rendering.md.
class VolumeCube : public Shape {
 public:
  explicit VolumeCube(const Box& box);
  Kind GetKind() const override { return Kind::VolumeCube; }

  const Box& GetBox() const { return box_; }
  void SetBox(const Box& box);
  const Box& TextureBox() const { return textureBox_; }
  void SetTextureBox(const Box& box) { textureBox_ = box; }
  // Distance between samples along a ray in object units (world units
  // scaled by the model's ModelScale); 0 (the default): the renderer's,
  // VoxelSpacing() / <Renderer sampling>.
  float SampleDistance() const { return sampleDistance_; }
  void SetSampleDistance(float d);  // d >= 0
  // The smallest voxel spacing in object units, which sampling and the
  // default opacity unit derive from; 0 (the default): from the Box, the
  // TextureBox and the texture's size. Bricks set their whole volume's.
  float VoxelSpacing() const { return voxelSpacing_; }
  void SetVoxelSpacing(float s);  // s >= 0

 private:
  Box box_;
  Box textureBox_{glm::vec3(0.0f), glm::vec3(1.0f)};
  float sampleDistance_ = 0.0f;
  float voxelSpacing_ = 0.0f;
};

// The physical box of a texture's voxel grid, centred on the origin and
// scaled so that its largest side is largestSide: size x spacing, so the
// volume keeps its aspect ratio (a 256x256x108 scan of 1.5 mm slices is
// not stretched into a cube).
Box VolumeBox(const Texture& texture, float largestSide = 1.0f);

// Opaque triangles with per-vertex normals (indices into the vertex arrays).
class Mesh : public Shape {
 public:
  Mesh() = default;
  Mesh(std::vector<glm::vec3> positions, std::vector<glm::vec3> normals,
       std::vector<std::uint32_t> indices);
  Kind GetKind() const override { return Kind::Mesh; }

  const std::vector<glm::vec3>& Positions() const { return positions_; }
  const std::vector<glm::vec3>& Normals() const { return normals_; }
  const std::vector<std::uint32_t>& Indices() const { return indices_; }

  static Mesh MakeBox(const Box& box);  // 12 triangles, flat normals

 private:
  std::vector<glm::vec3> positions_;
  std::vector<glm::vec3> normals_;
  std::vector<std::uint32_t> indices_;
};

}  // namespace aura
