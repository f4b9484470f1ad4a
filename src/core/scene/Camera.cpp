#include "aura/Camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include "aura/Error.h"

namespace aura {

void Camera::LookAt(const glm::vec3& eye, const glm::vec3& center, const glm::vec3& up) {
  AURA_ASSERT(eye != center, "aura::Camera::LookAt(): eye and center coincide");
  eye_ = eye;
  center_ = center;
  up_ = up;
}

void Camera::SetPerspective(float fovyRadians, float nearPlane, float farPlane) {
  AURA_ASSERT(nearPlane > 0.0f && farPlane > nearPlane,
              "aura::Camera::SetPerspective(): need 0 < near < far");
  SetFovY(fovyRadians);
  projection_ = Projection::Perspective;
  near_ = nearPlane;
  far_ = farPlane;
}

void Camera::SetOrthographic(float height, float nearPlane, float farPlane) {
  AURA_ASSERT(farPlane > nearPlane, "aura::Camera::SetOrthographic(): need near < far");
  SetHeight(height);
  projection_ = Projection::Orthographic;
  near_ = nearPlane;
  far_ = farPlane;
}

void Camera::SetFovY(float radians) {
  AURA_ASSERT(radians > 0.0f && radians < 3.14159f, "aura::Camera::SetFovY(): field of view must be in (0, pi)");
  fovy_ = radians;
}

void Camera::SetHeight(float height) {
  AURA_ASSERT(height > 0.0f, "aura::Camera::SetHeight(): height must be positive");
  height_ = height;
}

glm::mat4 Camera::ViewMatrix() const { return glm::lookAt(eye_, center_, up_); }

glm::mat4 Camera::ProjectionMatrix(float aspect) const {
  if (projection_ == Projection::Perspective) return glm::perspective(fovy_, aspect, near_, far_);
  const float h = 0.5f * height_, w = h * aspect;
  return glm::ortho(-w, w, -h, h, near_, far_);
}

}  // namespace aura
