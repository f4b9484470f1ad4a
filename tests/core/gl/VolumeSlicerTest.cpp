#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "core/gl/VolumeSlicer.h"

namespace aura {
namespace {

constexpr double kTolerance = 1e-5;

bool onBoxSurface(const Box& box, const glm::vec3& p) {
  bool onFace = false;
  for (int a = 0; a < 3; ++a) {
    if (p[a] < box.min[a] - kTolerance || p[a] > box.max[a] + kTolerance) return false;
    onFace = onFace || std::abs(p[a] - box.min[a]) < kTolerance || std::abs(p[a] - box.max[a]) < kTolerance;
  }
  return onFace;
}

// Every vertex on the plane and the box, every turn counter-clockwise around the normal.
void expectValidPolygon(const SlicePolygon& polygon, const Box& box, const glm::dvec3& normal,
                        double offset) {
  ASSERT_GE(polygon.count, 3u);
  ASSERT_LE(polygon.count, 6u);
  for (unsigned i = 0; i < polygon.count; ++i) {
    const glm::vec3& p = polygon.vertices[i];
    EXPECT_NEAR(glm::dot(normal, glm::dvec3(p)), offset, kTolerance) << "vertex " << i;
    EXPECT_TRUE(onBoxSurface(box, p)) << "vertex " << i;
  }
  for (unsigned i = 0; i < polygon.count; ++i) {
    const glm::dvec3 a(polygon.vertices[i]), b(polygon.vertices[(i + 1) % polygon.count]),
        c(polygon.vertices[(i + 2) % polygon.count]);
    EXPECT_GT(glm::dot(glm::cross(b - a, c - b), normal), 0.0) << "turn at vertex " << i + 1;
  }
}

TEST(VolumeSlicer, axisAlignedPlaneGivesTheBoxSection) {
  const Box box(-1, -2, -3, 1, 2, 3);
  const SlicePolygon polygon = IntersectPlaneBox(box, {0, 0, 1}, 0.5);
  ASSERT_EQ(polygon.count, 4u);
  expectValidPolygon(polygon, box, {0, 0, 1}, 0.5);
  for (unsigned i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(std::abs(polygon.vertices[i].x), 1.0f);
    EXPECT_FLOAT_EQ(std::abs(polygon.vertices[i].y), 2.0f);
  }
}

TEST(VolumeSlicer, planeThroughFaceGivesTheFace) {
  const Box box(0, 0, 0, 1, 1, 1);
  const SlicePolygon polygon = IntersectPlaneBox(box, {1, 0, 0}, 1.0);
  ASSERT_EQ(polygon.count, 4u);
  expectValidPolygon(polygon, box, {1, 0, 0}, 1.0);
}

TEST(VolumeSlicer, vertexCountsFromThreeToSix) {
  const Box box(0, 0, 0, 1, 1, 1);
  const glm::dvec3 diagonal = glm::normalize(glm::dvec3(1, 1, 1));
  struct Case {
    glm::dvec3 normal;
    double offset;
    unsigned count;
  } cases[] = {
      {diagonal, 0.5 / std::sqrt(3.0), 3},            // cuts a corner
      {glm::normalize(glm::dvec3(1, 1, 0)), 0.5, 4},  // parallel to z
      {glm::normalize(glm::dvec3(1, 1, 2)), 1.5 / std::sqrt(6.0), 5},
      {diagonal, 1.5 / std::sqrt(3.0), 6},  // through the centre
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.count);
    const SlicePolygon polygon = IntersectPlaneBox(box, c.normal, c.offset);
    EXPECT_EQ(polygon.count, c.count);
    expectValidPolygon(polygon, box, c.normal, c.offset);
  }
}

TEST(VolumeSlicer, planeMissingOrTouchingOnlyACornerGivesNothing) {
  const Box box(0, 0, 0, 1, 1, 1);
  const glm::dvec3 diagonal = glm::normalize(glm::dvec3(1, 1, 1));
  EXPECT_EQ(IntersectPlaneBox(box, diagonal, -0.1).count, 0u);
  EXPECT_EQ(IntersectPlaneBox(box, diagonal, 2.0).count, 0u);
  EXPECT_EQ(IntersectPlaneBox(box, diagonal, 0.0).count, 0u);  // touches corner (0,0,0)
}

TEST(VolumeSlicer, randomPlanesGiveValidPolygons) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Box box(-0.5f, -0.25f, -1.0f, 0.5f, 0.75f, 0.25f);
  int tested = 0;
  for (int i = 0; i < 500; ++i) {
    const glm::dvec3 normal = glm::normalize(glm::dvec3(unit(random), unit(random), unit(random)));
    const double offset = unit(random);
    const SlicePolygon polygon = IntersectPlaneBox(box, normal, offset);
    if (polygon.count == 0) continue;
    ++tested;
    expectValidPolygon(polygon, box, normal, offset);
  }
  EXPECT_GT(tested, 200);
}

TEST(VolumeSlicer, planesAreMultiplesOfTheSpacingAlongTheViewDirection) {
  // Looking along -z: dot(d, p) = -z, so box z in [-0.5, 0.5] meets k = -32..32 at spacing 1/64.
  const VolumeSlicer slicer(Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f), glm::mat4(1.0f), {0, 0, -1},
                            1.0f / 64);
  EXPECT_EQ(slicer.Front(), -32);
  EXPECT_EQ(slicer.Back(), 32);
  EXPECT_EQ(slicer.Count(), 65);
  const SlicePolygon polygon = slicer.Slice(16);
  ASSERT_EQ(polygon.count, 4u);
  for (unsigned i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(polygon.vertices[i].z, -0.25f);
}

TEST(VolumeSlicer, modelMatrixMovesThePlanesIntoObjectSpace) {
  // The box is scaled by 2 and moved to z = 10: world z in [9, 11] while object z is in [-0.5, 0.5].
  glm::mat4 model = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 10));
  model = glm::scale(model, glm::vec3(2.0f));
  const VolumeSlicer slicer(Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f), model, {0, 0, 1}, 0.5f);
  EXPECT_EQ(slicer.Front(), 18);
  EXPECT_EQ(slicer.Back(), 22);
  const SlicePolygon polygon = slicer.Slice(21);  // world z = 10.5
  ASSERT_EQ(polygon.count, 4u);
  for (unsigned i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(polygon.vertices[i].z, 0.25f);
}

TEST(VolumeSlicer, subBoxGetsSubsetOfTheWholeBoxPlanesWithTheSameOffsets) {
  const Box whole(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f);
  const Box bricks[] = {Box(-0.5f, -0.5f, -0.5f, 0.0f, 0.5f, 0.5f), Box(0.0f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f),
                        Box(-0.5f, -0.5f, 0.125f, 0.5f, 0.0f, 0.5f)};
  const glm::mat4 model = glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(0, 1, 0));
  const glm::vec3 d = glm::normalize(glm::vec3(0.4f, -0.3f, -1.0f));
  const float spacing = 0.01f;
  const VolumeSlicer all(whole, model, d, spacing);
  long long total = 0;
  for (const Box& brick : bricks) {
    const VolumeSlicer part(brick, model, d, spacing);
    ASSERT_FALSE(part.Empty());
    EXPECT_GE(part.Front(), all.Front());
    EXPECT_LE(part.Back(), all.Back());
    total += part.Count();
    // Same k, same plane: the polygon of the brick lies in the whole box's plane.
    for (int k = part.Back(); k >= part.Front(); --k) {
      const SlicePolygon piece = part.Slice(k);
      for (unsigned i = 0; i < piece.count; ++i) {
        const glm::vec3 world = glm::vec3(model * glm::vec4(piece.vertices[i], 1.0f));
        EXPECT_NEAR(glm::dot(d, world), VolumeSlicer::PlaneOffset(k, spacing), 1e-5);
      }
    }
  }
  EXPECT_GT(total, all.Count());  // the bricks overlap in depth
}

TEST(VolumeSlicer, backToFrontIsFromLargestToSmallestK) {
  // Eye at z = 5 looking along -z: plane k sits at world z = -k * spacing, so larger k is farther.
  const glm::vec3 eye(0, 0, 5), d(0, 0, -1);
  const float spacing = 0.1f;
  const VolumeSlicer slicer(Box(-1, -1, -1, 1, 1, 1), glm::mat4(1.0f), d, spacing);
  double previous = 1e30;  // distance from the eye along d
  for (int k = slicer.Back(); k >= slicer.Front(); --k) {
    const SlicePolygon polygon = slicer.Slice(k);
    ASSERT_EQ(polygon.count, 4u);
    const double depth = glm::dot(glm::dvec3(polygon.vertices[0]) - glm::dvec3(eye), glm::dvec3(d));
    EXPECT_LT(depth, previous) << "k = " << k;
    previous = depth;
  }
}

}  // namespace
}  // namespace aura
