#include "core/gl/View.h"

#include "aura/Camera.h"

namespace aura {

View MakeView(const Camera& camera, unsigned width, unsigned height) {
  View v;
  const glm::dmat4 viewMatrix(camera.ViewMatrix());
  const glm::dmat4 projection(camera.ProjectionMatrix(float(width) / float(height)));
  const glm::dmat4 inverse = glm::inverse(projection * viewMatrix);
  v.viewProjection = glm::mat4(projection * viewMatrix);
  const glm::dvec3 eye(camera.Eye());
  const glm::dvec3 d = glm::normalize(glm::dvec3(camera.Center()) - eye);
  v.eye = glm::vec3(eye);
  v.direction = glm::vec3(d);
  v.orthographic = camera.GetProjection() == Camera::Projection::Orthographic;
  v.nearPlane = camera.Near();
  v.farPlane = camera.Far();
  // A point of NDC (x, y, z) unprojects to inverse * (x, y, z, 1), which is
  // affine in the window coordinates: x = 2 fx / width - 1.
  const glm::dvec4 at0 = inverse * glm::dvec4(-1.0, -1.0, 0.0, 1.0);
  const glm::dvec4 perX = inverse * glm::dvec4(2.0 / width, 0.0, 0.0, 0.0);
  const glm::dvec4 perY = inverse * glm::dvec4(0.0, 2.0 / height, 0.0, 0.0);
  if (v.orthographic) {
    // w stays 1: the pixel's point on the plane dot(d, p) = 0.
    const auto onPlane0 = [&](const glm::dvec3& p) { return p - glm::dot(d, p) * d; };
    v.ray0 = glm::vec3(onPlane0(glm::dvec3(at0)));
    v.rayX = glm::vec3(onPlane0(glm::dvec3(perX)));
    v.rayY = glm::vec3(onPlane0(glm::dvec3(perY)));
  } else {
    // Direction from the eye: xyz / w - eye, scaled by w (any scale will do).
    const auto direction = [&](const glm::dvec4& h) { return glm::dvec3(h) - h.w * eye; };
    glm::dvec3 d0 = direction(at0), dx = direction(perX), dy = direction(perY);
    const double centre = glm::dot(d, d0 + 0.5 * width * dx + 0.5 * height * dy);
    v.ray0 = glm::vec3(d0 / centre);
    v.rayX = glm::vec3(dx / centre);
    v.rayY = glm::vec3(dy / centre);
  }
  return v;
}

}  // namespace aura
