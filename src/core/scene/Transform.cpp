#include "aura/Transform.h"

#include <glm/gtc/matrix_transform.hpp>

namespace aura {

Transform& Transform::Translate(const glm::vec3& t) {
  matrix_ = glm::translate(matrix_, t);
  return *this;
}

Transform& Transform::Rotate(float radians, const glm::vec3& axis) {
  matrix_ = glm::rotate(matrix_, radians, axis);
  return *this;
}

Transform& Transform::Scale(const glm::vec3& s) {
  matrix_ = glm::scale(matrix_, s);
  return *this;
}

}  // namespace aura
