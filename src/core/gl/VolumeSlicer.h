// View-aligned slicing of a box: which global slice planes cross it and the
// polygon of each (pure math, no GL).
#pragma once

#include <array>
#include <glm/glm.hpp>

#include "aura/Math.h"

namespace aura {

// A convex polygon: no vertices, or 3 to 6 ordered around it.
struct SlicePolygon {
  std::array<glm::vec3, 6> vertices{};
  unsigned count = 0;
};

// The polygon where the plane dot(normal, p) = offset cuts the box, its
// vertices counter-clockwise around normal (right-hand rule). Empty when the
// plane misses the box or only touches an edge or a corner.
SlicePolygon IntersectPlaneBox(const Box& box, const glm::dvec3& normal, double offset);

// The slice planes are global: perpendicular to the (unit) world view
// direction d at dot(d, p) = k * spacing for integer k. A box placed in the
// world by an affine model matrix meets planes Front() <= k <= Back();
// larger k is farther from the eye, so Back() down to Front() is back to
// front. Bricks of one volume get exactly the planes, with the same k, that
// the whole volume has where they overlap it.
class VolumeSlicer {
 public:
  VolumeSlicer(const Box& box, const glm::mat4& model, const glm::vec3& viewDirection, float spacing);

  int Back() const { return back_; }
  int Front() const { return front_; }
  bool Empty() const { return back_ < front_; }
  long long Count() const { return Empty() ? 0 : (long long)back_ - front_ + 1; }

  // dot(d, p) of plane k in world units, rounded to float the same way for every box.
  static float PlaneOffset(int k, float spacing) { return float(double(k) * double(spacing)); }
  // The polygon of plane k in the box's object space.
  SlicePolygon Slice(int k) const;

 private:
  Box box_;
  glm::dvec3 normal_;  // d in object space: the transpose of the model's linear part times d
  double shift_;       // dot(d, translation of the model)
  double spacing_;
  int front_ = 0, back_ = -1;
};

}  // namespace aura
