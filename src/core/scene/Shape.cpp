#include "aura/Shape.h"

#include <array>

#include "aura/Error.h"

namespace aura {

VolumeCube::VolumeCube(unsigned slices, const Box& box) : slices_(slices), box_(box) {
  AURA_ASSERT(slices > 0, "aura::VolumeCube::VolumeCube(): need at least one slice");
  AURA_ASSERT(glm::all(glm::lessThan(box.min, box.max)), "aura::VolumeCube::VolumeCube(): empty box");
  sliceSpacing_ = glm::length(box.Size()) / float(slices);
  opacityUnit_ = sliceSpacing_;
}

void VolumeCube::SetSliceSpacing(float s) {
  AURA_ASSERT(s > 0.0f, "aura::VolumeCube::SetSliceSpacing(): spacing must be positive");
  sliceSpacing_ = s;
}

void VolumeCube::SetOpacityUnit(float d) {
  AURA_ASSERT(d > 0.0f, "aura::VolumeCube::SetOpacityUnit(): distance must be positive");
  opacityUnit_ = d;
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
