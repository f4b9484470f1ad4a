// Small math types of the scene graph API, on top of GLM.
#pragma once

#include <glm/glm.hpp>

namespace aura {

// RGBA colour, components in [0, 1] (straight alpha unless stated).
using Color = glm::vec4;

// Axis-aligned box [min, max].
struct Box {
  glm::vec3 min{-1.0f};
  glm::vec3 max{1.0f};

  Box() = default;
  Box(glm::vec3 lo, glm::vec3 hi) : min(lo), max(hi) {}
  Box(float x0, float y0, float z0, float x1, float y1, float z1) : min(x0, y0, z0), max(x1, y1, z1) {}

  glm::vec3 Size() const { return max - min; }
  glm::vec3 Center() const { return 0.5f * (min + max); }
  bool operator==(const Box&) const = default;
};

}  // namespace aura
