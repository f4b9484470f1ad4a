// A group node whose children are placed by an affine transform.
#pragma once

#include <glm/glm.hpp>

#include "aura/Graph.h"

namespace aura {

// Translate/Rotate/Scale post-multiply the current matrix, as glTranslate
// and friends did: the last call acts first on the children.
class Transform : public Graph {
 public:
  using Graph::Graph;
  NodeType Type() const override { return NodeType::Transform; }

  Transform& Translate(const glm::vec3& t);
  Transform& Rotate(float radians, const glm::vec3& axis);
  Transform& Scale(const glm::vec3& s);
  void SetMatrix(const glm::mat4& m) { matrix_ = m; }
  const glm::mat4& Matrix() const { return matrix_; }

 private:
  glm::mat4 matrix_{1.0f};
};

}  // namespace aura
