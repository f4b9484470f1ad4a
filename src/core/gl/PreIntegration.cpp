#include "core/gl/PreIntegration.h"

#include <algorithm>
#include <cmath>

#include "aura/Error.h"

namespace aura {
namespace {

// Alpha 1 would be infinite extinction; 1 - 1e-6 keeps the exponentials
// finite and is opaque to 8 and 16 bits alike.
constexpr float kMaxAlpha = 1.0f - 1e-6f;

}  // namespace

std::vector<glm::vec4> PreIntegrate(const std::vector<Color>& table) {
  const std::size_t n = table.size();
  AURA_ASSERT(n >= 2, "aura::PreIntegrate(): need at least 2 entries");
  std::vector<double> tau(n);
  std::vector<glm::dvec3> color(n);  // straight
  for (std::size_t i = 0; i < n; ++i) {
    const double a = std::min(double(table[i].a), double(kMaxAlpha));
    tau[i] = a > 0.0 ? -std::log1p(-a) : 0.0;
    color[i] = a > 0.0 ? glm::dvec3(table[i]) / double(table[i].a) : glm::dvec3(0.0);
  }
  // Prefix sums of the trapezoids between neighbouring entries: the
  // integrals from entry 0 to entry i of tau and of tau * colour.
  std::vector<double> sumTau(n, 0.0);
  std::vector<glm::dvec3> sumColor(n, glm::dvec3(0.0));
  for (std::size_t i = 1; i < n; ++i) {
    sumTau[i] = sumTau[i - 1] + 0.5 * (tau[i - 1] + tau[i]);
    sumColor[i] = sumColor[i - 1] + 0.5 * (tau[i - 1] * color[i - 1] + tau[i] * color[i]);
  }
  std::vector<glm::vec4> out(n * n);
  for (std::size_t back = 0; back < n; ++back) {
    for (std::size_t front = 0; front < n; ++front) {
      const std::size_t lo = std::min(front, back), hi = std::max(front, back);
      double meanTau = tau[lo];
      glm::dvec3 c = color[lo];
      if (lo != hi) {
        const double integral = sumTau[hi] - sumTau[lo];
        meanTau = integral / double(hi - lo);
        c = integral > 0.0 ? (sumColor[hi] - sumColor[lo]) / integral : glm::dvec3(0.0);
      }
      out[back * n + front] = glm::vec4(glm::vec3(c), float(meanTau));
    }
  }
  return out;
}

}  // namespace aura
