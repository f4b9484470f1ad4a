// Shapes: the geometry of a Geometry node.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "aura/Math.h"

namespace aura {

class Shape {
 public:
  enum class Kind : std::uint8_t { VolumeCube, Mesh };
  virtual ~Shape() = default;
  virtual Kind GetKind() const = 0;
};

// A box filled by the first 3D texture of its Appearance, rendered by
// view-aligned slicing. Box is the part of object space that is drawn;
// TextureBox holds the texture coordinates at Box.min and Box.max (default
// [0,1]^3), so a brick can draw a sub-box of a cropped texture. Slice planes
// are global: perpendicular to the view direction at multiples of
// SliceSpacing from the origin, so bricks of one volume draw exactly the
// planes the whole volume would. Samples inside [Box.min, Box.max) belong
// to this shape (half-open, so neighbouring bricks share no sample).
class VolumeCube : public Shape {
 public:
  VolumeCube(unsigned slices, const Box& box);  // SliceSpacing = |box diagonal| / slices
  Kind GetKind() const override { return Kind::VolumeCube; }

  unsigned Slices() const { return slices_; }
  const Box& GetBox() const { return box_; }
  void SetBox(const Box& box) { box_ = box; }                // keeps the slice spacing
  const Box& TextureBox() const { return textureBox_; }
  void SetTextureBox(const Box& box) { textureBox_ = box; }
  float SliceSpacing() const { return sliceSpacing_; }
  void SetSliceSpacing(float s);
  // The distance over which the transfer function's alpha holds (default:
  // the slice spacing given at construction).
  float OpacityUnit() const { return opacityUnit_; }
  void SetOpacityUnit(float d);

 private:
  unsigned slices_;
  Box box_;
  Box textureBox_{glm::vec3(0.0f), glm::vec3(1.0f)};
  float sliceSpacing_;
  float opacityUnit_;
};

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
