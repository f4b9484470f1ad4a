// The viewpoint: a perspective or orthographic camera placed by look-at.
#pragma once

#include <glm/glm.hpp>

#include "aura/Node.h"

namespace aura {

class Camera : public Node {
 public:
  enum class Projection : std::uint8_t { Perspective, Orthographic };

  using Node::Node;
  NodeType Type() const override { return NodeType::Camera; }

  void LookAt(const glm::vec3& eye, const glm::vec3& center, const glm::vec3& up);
  void SetPerspective(float fovyRadians, float nearPlane, float farPlane);
  void SetOrthographic(float height, float nearPlane, float farPlane);  // height of the view volume
  void SetFovY(float radians);   // keeps the projection kind
  void SetHeight(float height);  // keeps the projection kind

  Projection GetProjection() const { return projection_; }
  const glm::vec3& Eye() const { return eye_; }
  const glm::vec3& Center() const { return center_; }
  const glm::vec3& Up() const { return up_; }
  float FovY() const { return fovy_; }
  float Height() const { return height_; }
  float Near() const { return near_; }
  float Far() const { return far_; }

  glm::mat4 ViewMatrix() const;
  glm::mat4 ProjectionMatrix(float aspect) const;  // aspect = width / height

 private:
  Projection projection_ = Projection::Perspective;
  glm::vec3 eye_{0.0f, 0.0f, 4.0f};
  glm::vec3 center_{0.0f};
  glm::vec3 up_{0.0f, 1.0f, 0.0f};
  float fovy_ = 0.7853982f;  // 45 degrees
  float height_ = 2.0f;
  float near_ = 0.1f;
  float far_ = 100.0f;
};

}  // namespace aura
