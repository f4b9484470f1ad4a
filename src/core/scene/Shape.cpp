#include "aura/Shape.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "aura/Error.h"
#include "aura/Texture.h"

namespace aura {

VolumeCube::VolumeCube(const Box& box) { SetBox(box); }

void VolumeCube::SetBox(const Box& box) {
  AURA_ASSERT(glm::all(glm::lessThan(box.min, box.max)), "aura::VolumeCube::SetBox(): empty box");
  box_ = box;
}

void VolumeCube::SetSampleDistance(float d) {
  // NaN fails the comparison too.
  AURA_ASSERT(d >= 0.0f && d < INFINITY, "aura::VolumeCube::SetSampleDistance(): need a finite distance >= 0");
  sampleDistance_ = d;
}

void VolumeCube::SetVoxelSpacing(float s) {
  AURA_ASSERT(s >= 0.0f && s < INFINITY, "aura::VolumeCube::SetVoxelSpacing(): need a finite spacing >= 0");
  voxelSpacing_ = s;
}

Box VolumeBox(const Texture& texture, float largestSide) {
  AURA_ASSERT(largestSide > 0.0f && largestSide < INFINITY, "aura::VolumeBox(): largestSide must be positive");
  const glm::vec3 extent = glm::vec3(texture.Size()) * texture.Spacing();
  const float largest = std::max({extent.x, extent.y, extent.z});
  AURA_ASSERT(largest > 0.0f && largest < INFINITY, "aura::VolumeBox(): the texture has no finite extent");
  const glm::vec3 half = 0.5f * extent * (largestSide / largest);
  return Box(-half, half);
}

Mesh::Mesh(std::vector<glm::vec3> positions, std::vector<glm::vec3> normals,
           std::vector<std::uint32_t> indices)
    : positions_(std::move(positions)), normals_(std::move(normals)), indices_(std::move(indices)) {
  AURA_ASSERT(positions_.size() == normals_.size(), "aura::Mesh::Mesh(): one normal per position needed");
  AURA_ASSERT(indices_.size() % 3 == 0, "aura::Mesh::Mesh(): index count is not a multiple of 3");
  for (auto i : indices_) AURA_ASSERT(i < positions_.size(), "aura::Mesh::Mesh(): index out of range");
}

Mesh Mesh::MakeBox(const Box& box) {
  // Each face gets its own four vertices so its normal stays flat.
  struct Face {
    glm::vec3 normal;
    std::array<glm::vec3, 4> corners;  // counter-clockwise seen from outside
  };
  const glm::vec3 a = box.min, b = box.max;
  const std::array<Face, 6> faces{{
      {{1, 0, 0}, {{{b.x, a.y, a.z}, {b.x, b.y, a.z}, {b.x, b.y, b.z}, {b.x, a.y, b.z}}}},
      {{-1, 0, 0}, {{{a.x, a.y, a.z}, {a.x, a.y, b.z}, {a.x, b.y, b.z}, {a.x, b.y, a.z}}}},
      {{0, 1, 0}, {{{a.x, b.y, a.z}, {a.x, b.y, b.z}, {b.x, b.y, b.z}, {b.x, b.y, a.z}}}},
      {{0, -1, 0}, {{{a.x, a.y, a.z}, {b.x, a.y, a.z}, {b.x, a.y, b.z}, {a.x, a.y, b.z}}}},
      {{0, 0, 1}, {{{a.x, a.y, b.z}, {b.x, a.y, b.z}, {b.x, b.y, b.z}, {a.x, b.y, b.z}}}},
      {{0, 0, -1}, {{{a.x, a.y, a.z}, {a.x, b.y, a.z}, {b.x, b.y, a.z}, {b.x, a.y, a.z}}}},
  }};
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
  for (const Face& f : faces) {
    const auto base = std::uint32_t(positions.size());
    for (const auto& c : f.corners) {
      positions.push_back(c);
      normals.push_back(f.normal);
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + i);
  }
  return Mesh(std::move(positions), std::move(normals), std::move(indices));
}

}  // namespace aura
