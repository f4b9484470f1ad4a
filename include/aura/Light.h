// A light source for opaque (Mesh) content.
#pragma once

#include <glm/glm.hpp>

#include "aura/Math.h"
#include "aura/Node.h"

namespace aura {

// A directional light (w = 0 in Position) or a point light (w = 1), in the
// coordinates of its parent.
class Light : public Node {
 public:
  using Node::Node;
  NodeType Type() const override { return NodeType::Light; }

  void SetPosition(const glm::vec4& p) { position_ = p; }
  const glm::vec4& Position() const { return position_; }
  void SetColor(const Color& c) { color_ = c; }
  const Color& GetColor() const { return color_; }
  void SetAmbient(float a) { ambient_ = a; }
  float Ambient() const { return ambient_; }

 private:
  glm::vec4 position_{0.3f, 0.5f, 1.0f, 0.0f};
  Color color_{1.0f};
  float ambient_ = 0.2f;
};

}  // namespace aura
