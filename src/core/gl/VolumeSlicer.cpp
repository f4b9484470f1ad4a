#include "core/gl/VolumeSlicer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aura {
namespace {

constexpr std::array<std::array<int, 2>, 12> kEdges{{{0, 1},
                                                     {2, 3},
                                                     {4, 5},
                                                     {6, 7},  // along x
                                                     {0, 2},
                                                     {1, 3},
                                                     {4, 6},
                                                     {5, 7},  // along y
                                                     {0, 4},
                                                     {1, 5},
                                                     {2, 6},
                                                     {3, 7}}};  // along z

glm::dvec3 corner(const Box& box, int i) {
  return {i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z};
}

int clampToInt(double v) {
  return int(std::clamp(v, double(std::numeric_limits<int>::min() / 2),
                        double(std::numeric_limits<int>::max() / 2)));
}

}  // namespace

SlicePolygon IntersectPlaneBox(const Box& box, const glm::dvec3& normal, double offset) {
  SlicePolygon polygon;
  std::array<double, 8> distance;
  for (int i = 0; i < 8; ++i) distance[i] = glm::dot(normal, corner(box, i)) - offset;

  // A vertex of the polygon lies on each edge whose ends are on opposite
  // sides; corners on the plane count once (closer than a tolerance that
  // scales with the box).
  const double scale = glm::length(normal) * glm::length(glm::dvec3(box.Size()));
  const double tolerance = 1e-9 * scale;
  std::array<glm::dvec3, 12> points;
  unsigned n = 0;
  const auto add = [&](const glm::dvec3& p) {
    for (unsigned i = 0; i < n; ++i)
      if (glm::length(points[i] - p) <= 1e-9 * glm::length(glm::dvec3(box.Size()))) return;
    points[n++] = p;
  };
  for (int i = 0; i < 8; ++i)
    if (std::abs(distance[i]) <= tolerance) add(corner(box, i));
  for (const auto& [a, b] : kEdges) {
    const double da = distance[a], db = distance[b];
    if (std::abs(da) <= tolerance || std::abs(db) <= tolerance || (da > 0) == (db > 0)) continue;
    const double t = da / (da - db);
    add(corner(box, a) + t * (corner(box, b) - corner(box, a)));
  }
  if (n < 3) return polygon;

  // Order by angle around the centroid in a basis of the plane.
  glm::dvec3 centre(0.0);
  for (unsigned i = 0; i < n; ++i) centre += points[i];
  centre /= double(n);
  const glm::dvec3 unit = glm::normalize(normal);
  const glm::dvec3 helper = std::abs(unit.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(helper, unit));
  const glm::dvec3 v = glm::cross(unit, u);
  std::array<double, 12> angle;
  std::array<unsigned, 12> order;
  for (unsigned i = 0; i < n; ++i) {
    const glm::dvec3 r = points[i] - centre;
    angle[i] = std::atan2(glm::dot(r, v), glm::dot(r, u));
    order[i] = i;
  }
  std::sort(order.begin(), order.begin() + n, [&](unsigned a, unsigned b) { return angle[a] < angle[b]; });
  polygon.count = std::min(n, 6u);
  for (unsigned i = 0; i < polygon.count; ++i) polygon.vertices[i] = glm::vec3(points[order[i]]);
  return polygon;
}

VolumeSlicer::VolumeSlicer(const Box& box, const glm::mat4& model, const glm::vec3& viewDirection,
                           float spacing)
    : box_(box), spacing_(spacing) {
  // World plane dot(d, M q + t) = c is the object plane dot(M^T d, q) = c - dot(d, t).
  const glm::dmat4 m(model);
  const glm::dvec3 d(viewDirection);
  normal_ = glm::transpose(glm::dmat3(m)) * d;
  shift_ = glm::dot(d, glm::dvec3(m[3]));
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (int i = 0; i < 8; ++i) {
    const double depth = glm::dot(normal_, corner(box, i)) + shift_;
    lo = std::min(lo, depth);
    hi = std::max(hi, depth);
  }
  front_ = clampToInt(std::ceil(lo / spacing_));
  back_ = clampToInt(std::floor(hi / spacing_));
}

SlicePolygon VolumeSlicer::Slice(int k) const {
  return IntersectPlaneBox(box_, normal_, double(PlaneOffset(k, float(spacing_))) - shift_);
}

}  // namespace aura
