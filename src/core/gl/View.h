// The camera of one frame as the renderers need it: the view-projection,
// the eye and view direction, and the ray through every pixel.
#pragma once

#include <glm/glm.hpp>

namespace aura {

class Camera;

// The ray of the pixel whose centre has window coordinates (fx, fy)
// (gl_FragCoord.xy) is r = ray0 + fx * rayX + fy * rayY: perspective, its
// direction from the eye, scaled so that dot(direction, r) = 1 at the image
// centre; orthographic, the pixel's point on the plane dot(direction, p) = 0,
// the ray running from there along direction. Computed in double precision,
// so every brick of a volume gets the same rays.
struct View {
  glm::mat4 viewProjection;
  glm::vec3 eye, direction;  // direction: unit, from the eye towards the centre
  bool orthographic = false;
  double nearPlane = 0, farPlane = 0;
  glm::vec3 ray0, rayX, rayY;
};

// The view of camera for a width x height image (aspect = width / height).
View MakeView(const Camera& camera, unsigned width, unsigned height);

}  // namespace aura
