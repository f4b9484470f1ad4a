#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "aura/Camera.h"
#include "core/gl/View.h"

namespace aura {
namespace {

constexpr unsigned kWidth = 67, kHeight = 41;  // prime, and not square

// The window coordinates that viewProjection puts p at.
glm::dvec2 window(const View& view, const glm::vec3& p) {
  const glm::dvec4 clip = glm::dmat4(view.viewProjection) * glm::dvec4(glm::dvec3(p), 1.0);
  return {(clip.x / clip.w + 1.0) * 0.5 * kWidth, (clip.y / clip.w + 1.0) * 0.5 * kHeight};
}

glm::vec3 ray(const View& view, double fx, double fy) {
  return view.ray0 + float(fx) * view.rayX + float(fy) * view.rayY;
}

const glm::dvec2 kPixels[] = {{0.5, 0.5}, {66.5, 0.5}, {0.5, 40.5}, {66.5, 40.5}, {33.5, 20.5}, {12.5, 31.5}};

TEST(View, perspectiveRaysRunFromTheEyeThroughTheirPixels) {
  Camera camera("camera");
  camera.LookAt({1.5f, -0.5f, 3.0f}, {0.2f, 0.1f, -0.3f}, {0, 1, 0});
  camera.SetPerspective(0.9f, 0.1f, 20.0f);
  const View view = MakeView(camera, kWidth, kHeight);
  EXPECT_FALSE(view.orthographic);
  EXPECT_EQ(view.eye, camera.Eye());
  EXPECT_NEAR(glm::length(view.direction), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(glm::normalize(camera.Center() - camera.Eye()) - view.direction), 0.0f, 1e-6f);
  EXPECT_NEAR(view.nearPlane, 0.1, 1e-7);
  EXPECT_NEAR(view.farPlane, 20.0, 1e-6);
  for (const glm::dvec2& pixel : kPixels) {
    SCOPED_TRACE(testing::Message() << pixel.x << "," << pixel.y);
    const glm::vec3 r = ray(view, pixel.x, pixel.y);
    for (float t : {0.5f, 2.0f, 7.0f}) {
      const glm::dvec2 w = window(view, view.eye + t * r);
      EXPECT_NEAR(w.x, pixel.x, 1e-3);
      EXPECT_NEAR(w.y, pixel.y, 1e-3);
    }
  }
  EXPECT_NEAR(glm::dot(view.direction, ray(view, kWidth / 2.0, kHeight / 2.0)), 1.0f, 1e-5f);
}

TEST(View, orthographicRaysStartOnPlaneZeroAndRunAlongTheViewDirection) {
  Camera camera("camera");
  camera.LookAt({0.9f, 0.6f, 1.6f}, {0.0f, 0.1f, 0.0f}, {0, 1, 0});
  camera.SetOrthographic(1.6f, 0.1f, 10.0f);
  const View view = MakeView(camera, kWidth, kHeight);
  EXPECT_TRUE(view.orthographic);
  for (const glm::dvec2& pixel : kPixels) {
    SCOPED_TRACE(testing::Message() << pixel.x << "," << pixel.y);
    const glm::vec3 p = ray(view, pixel.x, pixel.y);
    EXPECT_NEAR(glm::dot(view.direction, p), 0.0f, 1e-5f);
    for (float t : {0.0f, 1.0f, 2.5f}) {
      const glm::dvec2 w = window(view, p + t * view.direction);
      EXPECT_NEAR(w.x, pixel.x, 1e-3);
      EXPECT_NEAR(w.y, pixel.y, 1e-3);
    }
  }
}

}  // namespace
}  // namespace aura
