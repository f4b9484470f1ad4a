#include <algorithm>
#include <cmath>

#include "aura/Camera.h"
#include "aura/Error.h"
#include "aura/Reactor.h"
#include "aura/Scene.h"

namespace aura {
namespace {

constexpr int kLeftButton = 0, kRightButton = 1, kShift = 1;  // GLFW codes

// A unit vector perpendicular to `up`, for an eye straight above the centre.
glm::vec3 anyPerpendicular(const glm::vec3& up) {
  const glm::vec3 axis = std::abs(up.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(up, axis));
}

// The eye turned about the centre: azimuth about `up`, then elevation above
// the plane perpendicular to it, clamped to +-maxElevation.
glm::vec3 orbit(const Camera& camera, float azimuth, float elevation, float maxElevation) {
  const glm::vec3 up = glm::normalize(camera.Up());
  const glm::vec3 offset = camera.Eye() - camera.Center();
  const float r = glm::length(offset);
  const float height = glm::dot(offset, up);
  const glm::vec3 flat = offset - height * up;
  const glm::vec3 dir = glm::length(flat) > 1e-6f * r ? glm::normalize(flat) : anyPerpendicular(up);
  // dir is perpendicular to up: Rodrigues' rotation reduces to two terms.
  const glm::vec3 turned = dir * std::cos(azimuth) + glm::cross(up, dir) * std::sin(azimuth);
  const float el = std::clamp(std::asin(std::clamp(height / r, -1.0f, 1.0f)) + elevation, -maxElevation,
                              maxElevation);
  return camera.Center() + r * (std::cos(el) * turned + std::sin(el) * up);
}

// World units per pixel in the plane through the centre.
float worldPerPixel(const Camera& camera, float viewportHeight) {
  const float height = camera.GetProjection() == Camera::Projection::Orthographic
                           ? camera.Height()
                           : 2.0f * glm::length(camera.Eye() - camera.Center()) * std::tan(0.5f * camera.FovY());
  return height / viewportHeight;
}

}  // namespace

TrackballReactor::TrackballReactor(Options options) : options_(options) {
  AURA_ASSERT(options_.viewportHeight > 0 && options_.minDistance > 0 && options_.maxDistance >= options_.minDistance &&
                  options_.zoomPerStep > 0 && options_.maxElevation > 0 && options_.maxElevation < 1.5707964f,
              "aura::TrackballReactor: need viewportHeight > 0, 0 < minDistance <= maxDistance, zoomPerStep > 0, "
              "0 < maxElevation < pi/2");
}

bool TrackballReactor::React(const InputEvent& e, Scene& scene) {
  Camera& camera = *scene.GetCamera();
  using Kind = InputEvent::Kind;
  switch (e.kind) {
    case Kind::Resize:
      if (e.y > 0) options_.viewportHeight = float(e.y);
      return false;
    case Kind::MouseButton:
      if (e.action == 0) {
        mode_ = Mode::None;
      } else if (e.key == kLeftButton || e.key == kRightButton) {
        mode_ = e.key == kRightButton || (e.mods & kShift) ? Mode::Pan : Mode::Orbit;
        lastX_ = e.x;
        lastY_ = e.y;
      }
      return false;
    case Kind::MouseMove: {
      if (mode_ == Mode::None) return false;
      const float dx = float(e.x - lastX_), dy = float(e.y - lastY_);
      lastX_ = e.x;
      lastY_ = e.y;
      if (dx == 0 && dy == 0) return false;
      if (mode_ == Mode::Orbit) {
        const float k = options_.radiansPerPixel;
        camera.LookAt(orbit(camera, -dx * k, dy * k, options_.maxElevation), camera.Center(), camera.Up());
      } else {
        const glm::vec3 forward = glm::normalize(camera.Center() - camera.Eye());
        const glm::vec3 right = glm::normalize(glm::cross(forward, camera.Up()));
        const glm::vec3 screenUp = glm::cross(right, forward);
        const glm::vec3 shift = (-dx * right + dy * screenUp) * worldPerPixel(camera, options_.viewportHeight);
        camera.LookAt(camera.Eye() + shift, camera.Center() + shift, camera.Up());
      }
      return true;
    }
    case Kind::Scroll: {
      if (e.y == 0) return false;
      const glm::vec3 offset = camera.Eye() - camera.Center();
      const float r = glm::length(offset);
      const float next = std::clamp(r * std::pow(options_.zoomPerStep, float(e.y)), options_.minDistance,
                                    options_.maxDistance);
      if (next == r) return false;
      camera.LookAt(camera.Center() + offset * (next / r), camera.Center(), camera.Up());
      return true;
    }
    default:
      return false;
  }
}

}  // namespace aura
