#include "aura/TransferFunction.h"

#include <algorithm>
#include <cmath>

#include "aura/Error.h"

namespace aura {

TransferFunction::TransferFunction(std::vector<Point> points, bool normalized)
    : points_(std::move(points)), normalized_(normalized) {
  std::stable_sort(points_.begin(), points_.end(),
                   [](const Point& a, const Point& b) { return a.value < b.value; });
}

void TransferFunction::AddPoint(float value, const Color& color) {
  auto it = std::upper_bound(points_.begin(), points_.end(), value,
                             [](float v, const Point& p) { return v < p.value; });
  points_.insert(it, Point{value, color});
  ++revision_;
}

void TransferFunction::SetPoints(std::vector<Point> points) {
  std::stable_sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.value < b.value; });
  points_ = std::move(points);
  ++revision_;
}

void TransferFunction::SetOpacityUnit(float d) {
  AURA_ASSERT(d >= 0.0f && d < INFINITY, "aura::TransferFunction::SetOpacityUnit(): need a finite distance >= 0");
  opacityUnit_ = d;
  ++revision_;
}

Color TransferFunction::Evaluate(float value) const {
  if (points_.empty()) return Color(0.0f);
  if (value <= points_.front().value) return points_.front().color;
  if (value >= points_.back().value) return points_.back().color;
  auto hi = std::upper_bound(points_.begin(), points_.end(), value,
                             [](float v, const Point& p) { return v < p.value; });
  auto lo = hi - 1;
  const float t = (value - lo->value) / (hi->value - lo->value);
  return glm::mix(lo->color, hi->color, t);
}

std::vector<Color> TransferFunction::Table(float lo, float hi, unsigned n) const {
  AURA_ASSERT(n >= 2, "aura::TransferFunction::Table(): need at least 2 entries");
  if (normalized_) {
    lo = 0.0f;
    hi = 1.0f;
  }
  std::vector<Color> table(n);
  for (unsigned i = 0; i < n; ++i) {
    const Color c = Evaluate(lo + (hi - lo) * float(i) / float(n - 1));
    table[i] = Color(glm::vec3(c) * c.a, c.a);
  }
  return table;
}

}  // namespace aura
