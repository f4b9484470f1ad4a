#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/gl/PreIntegration.h"

namespace aura {
namespace {

// n premultiplied entries of straight colour c and alpha a(i).
std::vector<Color> table(const glm::vec3& c, const std::vector<float>& alphas) {
  std::vector<Color> t;
  for (float a : alphas) t.push_back(Color(c * a, a));
  return t;
}

TEST(PreIntegration, aSegmentAtOneValueHasThatEntrysExtinctionAndColour) {
  const std::vector<Color> t = {Color(0.0f), Color(glm::vec3(0.4f, 0.2f, 0.1f) * 0.5f, 0.5f), Color(0.0f)};
  const std::vector<glm::vec4> p = PreIntegrate(t);
  ASSERT_EQ(p.size(), 9u);
  const glm::vec4 e = p[1 * 3 + 1];
  EXPECT_NEAR(e.a, -std::log(0.5), 1e-6);  // so 1 - exp(-e.a L) = 1 - 0.5^L: the opacity correction
  EXPECT_NEAR(e.r, 0.4f, 1e-6);
  EXPECT_NEAR(e.g, 0.2f, 1e-6);
  EXPECT_NEAR(e.b, 0.1f, 1e-6);
}

TEST(PreIntegration, segmentsAverageTheExtinctionTheyCross) {
  // tau = -ln(1 - a): 0, t1, t2 at entries 0, 1, 2 (trapezoids between them).
  const std::vector<Color> t = table(glm::vec3(1.0f), {0.0f, 0.2f, 0.6f});
  const double t1 = -std::log(0.8), t2 = -std::log(0.4);
  const std::vector<glm::vec4> p = PreIntegrate(t);
  EXPECT_NEAR(p[2 * 3 + 0].a, ((0 + t1) / 2 + (t1 + t2) / 2) / 2, 1e-6);  // back 2, front 0
  EXPECT_EQ(p[2 * 3 + 0], p[0 * 3 + 2]);                                 // the direction does not matter
  EXPECT_NEAR(p[1 * 3 + 0].a, t1 / 2, 1e-6);
  EXPECT_NEAR(p[2 * 3 + 0].r, 1.0f, 1e-6);  // one colour throughout
}

TEST(PreIntegration, colourIsWeightedByExtinction) {
  // Red where clear, blue where opaque: the blue end dominates.
  std::vector<Color> t = {Color(0.0f), Color(0.0f, 0.0f, 0.9f, 0.9f)};
  const std::vector<glm::vec4> p = PreIntegrate(t);
  EXPECT_NEAR(p[1 * 2 + 0].b, 1.0f, 1e-6);
  EXPECT_EQ(p[1 * 2 + 0].r, 0.0f);
}

TEST(PreIntegration, segmentsThatCrossOnlyClearEntriesAreExactlyClear) {
  const std::vector<Color> t = table(glm::vec3(1.0f), {0.0f, 0.0f, 0.0f, 0.5f});
  const std::vector<glm::vec4> p = PreIntegrate(t);
  for (int f = 0; f < 3; ++f)
    for (int b = 0; b < 3; ++b) EXPECT_EQ(p[std::size_t(b * 4 + f)], glm::vec4(0.0f)) << f << "," << b;
  EXPECT_GT(p[3 * 4 + 2].a, 0.0f);
}

TEST(PreIntegration, opaqueEntriesStayFinite) {
  const std::vector<glm::vec4> p = PreIntegrate(table(glm::vec3(1.0f), {1.0f, 1.0f}));
  for (const glm::vec4& e : p) {
    EXPECT_TRUE(std::isfinite(e.a));
    EXPECT_GT(1.0 - std::exp(-double(e.a)), 1.0 - 1e-5);
  }
}

}  // namespace
}  // namespace aura
