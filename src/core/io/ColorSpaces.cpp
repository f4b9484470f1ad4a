#include "core/io/ColorSpaces.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace aura {
namespace {

using glm::dvec3;
constexpr double kPi = std::numbers::pi;
const dvec3 kWhite(0.9505, 1.0, 1.089);  // D65, as VTK's vtkMath uses it

dvec3 hsvFromRgb(const dvec3& c) {
  const double max = std::max({c.r, c.g, c.b}), min = std::min({c.r, c.g, c.b}), d = max - min;
  double h = 0.0;
  if (d > 0.0) {
    if (max == c.r)
      h = (c.g - c.b) / d / 6.0;
    else if (max == c.g)
      h = (2.0 + (c.b - c.r) / d) / 6.0;
    else
      h = (4.0 + (c.r - c.g) / d) / 6.0;
    if (h < 0.0) h += 1.0;
  }
  return {h, max > 0.0 ? d / max : 0.0, max};
}

dvec3 rgbFromHsv(const dvec3& hsv) {
  const double h = 6.0 * (hsv.x - std::floor(hsv.x)), s = hsv.y, v = hsv.z;
  const int sector = std::min(int(h), 5);
  const double f = h - sector, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

dvec3 labFromRgb(const dvec3& c) {
  const auto linear = [](double v) { return v > 0.04045 ? std::pow((v + 0.055) / 1.055, 2.4) : v / 12.92; };
  const dvec3 l(linear(c.r), linear(c.g), linear(c.b));
  const dvec3 xyz(0.4124 * l.r + 0.3576 * l.g + 0.1805 * l.b, 0.2126 * l.r + 0.7152 * l.g + 0.0722 * l.b,
                  0.0193 * l.r + 0.1192 * l.g + 0.9505 * l.b);
  const auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
  const dvec3 n(f(xyz.x / kWhite.x), f(xyz.y / kWhite.y), f(xyz.z / kWhite.z));
  return {116.0 * n.y - 16.0, 500.0 * (n.x - n.y), 200.0 * (n.y - n.z)};
}

// Out-of-gamut colours are scaled down and clipped, as vtkMath::XYZToRGB does.
dvec3 rgbFromLab(const dvec3& lab) {
  const double fy = (lab.x + 16.0) / 116.0, fx = lab.y / 500.0 + fy, fz = fy - lab.z / 200.0;
  const auto g = [](double f) { return f * f * f > 0.008856 ? f * f * f : (f - 16.0 / 116.0) / 7.787; };
  const dvec3 xyz = dvec3(g(fx), g(fy), g(fz)) * kWhite;
  dvec3 l(3.2406 * xyz.x - 1.5372 * xyz.y - 0.4986 * xyz.z, -0.9689 * xyz.x + 1.8758 * xyz.y + 0.0415 * xyz.z,
          0.0557 * xyz.x - 0.2040 * xyz.y + 1.0570 * xyz.z);
  const auto gamma = [](double v) { return v > 0.0031308 ? 1.055 * std::pow(v, 1.0 / 2.4) - 0.055 : 12.92 * v; };
  dvec3 c(gamma(l.r), gamma(l.g), gamma(l.b));
  const double max = std::max({c.r, c.g, c.b});
  if (max > 1.0) c /= max;
  return glm::max(c, dvec3(0.0));
}

// Msh: Lab in polar form (magnitude, saturation angle, hue angle).
dvec3 mshFromLab(const dvec3& lab) {
  const double m = glm::length(lab);
  const double s = m > 0.001 ? std::acos(lab.x / m) : 0.0;
  return {m, s, s > 0.001 ? std::atan2(lab.z, lab.y) : 0.0};
}

dvec3 labFromMsh(const dvec3& msh) {
  const double chroma = msh.x * std::sin(msh.y);
  return {msh.x * std::cos(msh.y), chroma * std::cos(msh.z), chroma * std::sin(msh.z)};
}

double angleBetween(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2.0 * kPi);
  return d > kPi ? 2.0 * kPi - d : d;
}

// A hue for an unsaturated end that keeps the perceived change even.
double adjustedHue(const dvec3& saturated, double unsaturatedM) {
  if (saturated.x >= unsaturatedM - 0.1) return saturated.z;
  const double spin =
      saturated.y * std::sqrt(unsaturatedM * unsaturatedM - saturated.x * saturated.x) /
      (saturated.x * std::sin(saturated.y));
  return saturated.z > -0.3 * kPi ? saturated.z + spin : saturated.z - spin;
}

dvec3 diverging(const dvec3& a, const dvec3& b, double s) {
  dvec3 m1 = mshFromLab(labFromRgb(a)), m2 = mshFromLab(labFromRgb(b));
  if (m1.y > 0.05 && m2.y > 0.05 && angleBetween(m1.z, m2.z) > 0.33 * kPi) {
    const double mid = std::max({m1.x, m2.x, 88.0});
    if (s < 0.5) {
      m2 = dvec3(mid, 0.0, 0.0);
      s *= 2.0;
    } else {
      m1 = dvec3(mid, 0.0, 0.0);
      s = 2.0 * s - 1.0;
    }
  }
  if (m1.y < 0.05 && m2.y > 0.05)
    m1.z = adjustedHue(m2, m1.x);
  else if (m2.y < 0.05 && m1.y > 0.05)
    m2.z = adjustedHue(m1, m2.x);
  return rgbFromLab(labFromMsh(glm::mix(m1, m2, s)));
}

}  // namespace

glm::vec3 interpolateColor(ColorSpace space, const glm::vec3& a, const glm::vec3& b, double s, bool hsvWrap) {
  const dvec3 da(a), db(b);
  switch (space) {
    case ColorSpace::Rgb: return glm::vec3(glm::mix(da, db, s));
    case ColorSpace::Hsv: {
      dvec3 h1 = hsvFromRgb(da), h2 = hsvFromRgb(db);
      if (hsvWrap && std::abs(h1.x - h2.x) > 0.5) (h1.x > h2.x ? h1.x : h2.x) -= 1.0;
      return glm::vec3(rgbFromHsv(glm::mix(h1, h2, s)));
    }
    case ColorSpace::Lab: return glm::vec3(rgbFromLab(glm::mix(labFromRgb(da), labFromRgb(db), s)));
    case ColorSpace::Diverging: return glm::vec3(diverging(da, db, s));
  }
  return a;
}

}  // namespace aura
