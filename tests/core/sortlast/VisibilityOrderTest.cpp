#include <gtest/gtest.h>

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "aura/Camera.h"
#include "core/sortlast/VisibilityOrder.h"

namespace aura {
namespace {

// A volume of 40x36x28 voxels of (1, 1.2, 1.5) mm, its grid centred on the
// origin, placed by a rotation, a non-uniform scale and a translation.
const glm::uvec3 kSize(40, 36, 28);
const Box kGrid(-20.0f, -21.6f, -21.0f, 20.0f, 21.6f, 21.0f);

glm::mat4 placement() {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), {3.0f, -2.0f, 1.0f});
  m = glm::rotate(m, 0.7f, glm::normalize(glm::vec3(1.0f, 2.0f, -0.5f)));
  return glm::scale(m, {0.05f, 0.04f, 0.06f});
}

// Brick r's box in object space, in double like the order's own planes: an
// eye within float rounding of a plane must not see it on the other side.
struct DoubleBox {
  glm::dvec3 min, max;
};

DoubleBox brickBox(const KdTree& tree, const Box& grid, unsigned rank) {
  const Brick& b = tree.BrickOf(rank);
  DoubleBox box;
  for (unsigned a = 0; a < 3; ++a) {
    const double g0 = grid.min[a], g1 = grid.max[a];
    const double x0 = g0 + double(b.lo[a]) / tree.Size()[a] * (g1 - g0);
    const double x1 = g0 + double(b.hi[a]) / tree.Size()[a] * (g1 - g0);
    box.min[a] = std::min(x0, x1);
    box.max[a] = std::max(x0, x1);
  }
  return box;
}

// The parameter interval [t0, t1] of o + t d inside box (t0 >= tMin); empty if t0 >= t1.
std::pair<double, double> clip(const DoubleBox& box, const glm::dvec3& o, const glm::dvec3& d, double tMin) {
  double t0 = tMin, t1 = std::numeric_limits<double>::max();
  for (unsigned a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < box.min[a] || o[a] > box.max[a]) return {1.0, 0.0};
      continue;
    }
    double u = (box.min[a] - o[a]) / d[a], v = (box.max[a] - o[a]) / d[a];
    if (u > v) std::swap(u, v);
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  return {t0, t1};
}

struct Violation {
  bool found = false;
  unsigned nearer = 0, farther = 0;
};

// Shoots `rays` rays from the eye (or, orthographic, along the view
// direction) through random points of the grid; along each, every brick hit
// nearer the eye must come later in `order` than the one hit behind it.
Violation checkAlongRays(const KdTree& tree, const Box& grid, const glm::mat4& model, const Camera& camera,
                         const std::vector<unsigned>& order, unsigned rays, std::mt19937& rng) {
  std::vector<unsigned> position(order.size());
  for (unsigned i = 0; i < order.size(); ++i) position[order[i]] = i;
  const glm::dmat4 inverse = glm::inverse(glm::dmat4(model));
  const glm::dvec3 eye = glm::dvec3(inverse * glm::dvec4(glm::dvec3(camera.Eye()), 1.0));
  const glm::dvec3 view = glm::dmat3(inverse) * glm::dvec3(glm::normalize(camera.Center() - camera.Eye()));
  const bool orthographic = camera.GetProjection() == Camera::Projection::Orthographic;
  std::vector<DoubleBox> boxes;
  for (unsigned r = 0; r < tree.Ranks(); ++r) boxes.push_back(brickBox(tree, grid, r));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double length = glm::length(glm::dvec3(grid.max - grid.min));
  for (unsigned i = 0; i < rays; ++i) {
    glm::dvec3 target;
    for (unsigned a = 0; a < 3; ++a) target[a] = grid.min[a] + unit(rng) * (grid.max[a] - grid.min[a]);
    glm::dvec3 o, d;
    if (orthographic) {
      d = glm::normalize(view);
      o = target - 4.0 * length * d;
    } else {
      o = eye;
      d = target - eye;
      if (glm::length(d) < 1e-9) continue;
      d = glm::normalize(d);
    }
    std::vector<std::pair<double, unsigned>> hits;  // entry parameter, rank
    for (unsigned r = 0; r < tree.Ranks(); ++r) {
      const auto [t0, t1] = clip(boxes[r], o, d, orthographic ? -std::numeric_limits<double>::max() : 0.0);
      if (t1 - t0 > 1e-6 * length) hits.push_back({t0, r});
    }
    std::sort(hits.begin(), hits.end());
    for (std::size_t k = 1; k < hits.size(); ++k) {
      const unsigned nearer = hits[k - 1].second, farther = hits[k].second;
      if (position[nearer] < position[farther]) return {true, nearer, farther};
    }
  }
  return {};
}

struct Viewpoint {
  std::shared_ptr<Camera> camera = std::make_shared<Camera>();
  std::string description;
};

// Random cameras: eyes outside the volume (1.1 to 4 radii from its centre),
// inside it, and on the planes through a split (the planes extended beyond
// the volume), perspective and orthographic.
Viewpoint randomViewpoint(const KdTree& tree, const Box& grid, const glm::mat4& model, unsigned i, std::mt19937& rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<float> normal;
  const glm::vec3 centre = glm::vec3(model * glm::vec4(grid.Center(), 1.0f));
  const float radius = 0.5f * glm::length(glm::vec3(model * glm::vec4(grid.max - grid.min, 0.0f)));
  glm::vec3 object;
  std::string kind;
  switch (i % 4) {
    case 0:
    case 1: {
      const glm::vec3 dir = glm::normalize(glm::vec3(normal(rng), normal(rng), normal(rng)));
      const glm::vec3 eye = centre + dir * radius * (1.1f + 2.9f * unit(rng));
      object = glm::vec3(glm::inverse(model) * glm::vec4(eye, 1.0f));
      kind = "outside";
      break;
    }
    case 2:
      for (unsigned a = 0; a < 3; ++a) object[a] = grid.min[a] + unit(rng) * (grid.max[a] - grid.min[a]);
      kind = "inside";
      break;
    default: {
      // On the plane of a random split, anywhere in a box twice the volume's size.
      const KdNode* node = &tree.Root();
      std::uniform_int_distribution<std::size_t> pick(0, tree.Nodes().size() - 1);
      for (int tries = 0; tries < 16 && node->IsLeaf(); ++tries) node = &tree.Nodes()[pick(rng)];
      for (unsigned a = 0; a < 3; ++a)
        object[a] = grid.min[a] + (2.0f * unit(rng) - 0.5f) * (grid.max[a] - grid.min[a]);
      if (!node->IsLeaf()) {
        const unsigned a = node->axis;
        object[a] = grid.min[a] + float(node->split) / tree.Size()[a] * (grid.max[a] - grid.min[a]);
      }
      kind = "on a split plane";
    }
  }
  const glm::vec3 eye = glm::vec3(model * glm::vec4(object, 1.0f));
  glm::vec3 target;
  for (unsigned a = 0; a < 3; ++a) target[a] = grid.min[a] + unit(rng) * (grid.max[a] - grid.min[a]);
  glm::vec3 center = glm::vec3(model * glm::vec4(target, 1.0f));
  if (glm::length(center - eye) < 1e-3f) center = centre + glm::vec3(0.1f, 0.0f, 0.0f);
  Viewpoint v;
  v.camera->LookAt(eye, center, {0, 1, 0});
  if (i % 3 == 0) {
    v.camera->SetOrthographic(2.0f, -10.0f, 10.0f);
    kind += ", orthographic";
  } else {
    v.camera->SetPerspective(0.8f, 0.01f, 100.0f);
    kind += ", perspective";
  }
  v.description = kind + " viewpoint " + std::to_string(i);
  return v;
}

std::string orderText(const std::vector<unsigned>& order) {
  std::string s;
  for (unsigned r : order) s += (s.empty() ? "" : " ") + std::to_string(r);
  return s;
}

TEST(VisibilityOrder, bspOrderIsValidAlongEveryRayFromAnyViewpoint) {
  std::mt19937 rng(1234);
  const glm::mat4 model = placement();
  // A reversed grid (a flipped TextureBox) puts voxel 0 at the top of x.
  const Box flipped(kGrid.max.x, kGrid.min.y, kGrid.min.z, kGrid.min.x, kGrid.max.y, kGrid.max.z);
  unsigned checked = 0;
  for (const Box& grid : {kGrid, flipped})
    for (unsigned n = 2; n <= 8; ++n) {
      const KdTree tree = Decompose(kSize, {1.0f, 1.2f, 1.5f}, n);
      for (unsigned i = 0; i < 120; ++i) {
        const Viewpoint v = randomViewpoint(tree, grid, model, i, rng);
        const std::vector<unsigned> order = BackToFront(tree, grid, model, *v.camera, Order::Bsp);
        ASSERT_EQ(order.size(), n);
        std::vector<unsigned> sorted = order;
        std::sort(sorted.begin(), sorted.end());
        for (unsigned r = 0; r < n; ++r) ASSERT_EQ(sorted[r], r);
        const Violation bad = checkAlongRays(tree, grid, model, *v.camera, order, 400, rng);
        EXPECT_FALSE(bad.found) << "n=" << n << ", " << v.description << ": order " << orderText(order) << " puts rank "
                                << bad.nearer << " before rank " << bad.farther << " which it hides";
        ++checked;
      }
    }
  EXPECT_EQ(checked, 2u * 7u * 120u);
}

// The binary-swap view of the same decision: at every inner node the child in
// front comes, whole, after the other one in the bsp order.
TEST(VisibilityOrder, leftInFrontAgreesWithTheBspOrderAtEveryNode) {
  std::mt19937 rng(99);
  const glm::mat4 model = placement();
  for (unsigned n = 2; n <= 16; ++n) {
    const KdTree tree = Decompose(kSize, {1.0f, 1.2f, 1.5f}, n);
    for (unsigned i = 0; i < 40; ++i) {
      const Viewpoint v = randomViewpoint(tree, kGrid, model, i, rng);
      const std::vector<bool> front = LeftInFront(tree, kGrid, model, *v.camera);
      const std::vector<unsigned> order = BackToFront(tree, kGrid, model, *v.camera, Order::Bsp);
      ASSERT_EQ(front.size(), tree.Nodes().size());
      std::vector<unsigned> position(n);
      for (unsigned k = 0; k < n; ++k) position[order[k]] = k;
      for (std::size_t k = 0; k < tree.Nodes().size(); ++k) {
        const KdNode& node = tree.Nodes()[k];
        if (node.IsLeaf()) {
          EXPECT_FALSE(front[k]);
          continue;
        }
        const KdNode& l = tree.Nodes()[node.left];
        const KdNode& r = tree.Nodes()[node.right];
        unsigned lMin = n, lMax = 0, rMin = n, rMax = 0;
        for (unsigned q = l.firstRank; q < l.firstRank + l.ranks; ++q) {
          lMin = std::min(lMin, position[q]);
          lMax = std::max(lMax, position[q]);
        }
        for (unsigned q = r.firstRank; q < r.firstRank + r.ranks; ++q) {
          rMin = std::min(rMin, position[q]);
          rMax = std::max(rMax, position[q]);
        }
        if (front[k])
          EXPECT_GT(lMin, rMax) << v.description;
        else
          EXPECT_GT(rMin, lMax) << v.description;
      }
    }
  }
}

TEST(VisibilityOrder, sidesFollowTheEyeAndTheViewDirection) {
  const KdTree tree = Decompose({8, 4, 4}, glm::vec3(1.0f), 2);  // split x at 4
  const Box grid(0, 0, 0, 8, 4, 4);
  const glm::mat4 identity(1.0f);
  Camera camera;
  camera.SetPerspective(0.8f, 0.1f, 100.0f);
  // Eye at x = 6, looking away from the split (towards +x): the right brick is still in front.
  camera.LookAt({6, 2, 2}, {20, 2, 2}, {0, 1, 0});
  EXPECT_EQ(BackToFront(tree, grid, identity, camera, Order::Bsp), (std::vector<unsigned>{0, 1}));
  camera.LookAt({1, 9, 2}, {7, 2, 2}, {0, 0, 1});
  EXPECT_EQ(BackToFront(tree, grid, identity, camera, Order::Bsp), (std::vector<unsigned>{1, 0}));
  EXPECT_TRUE(LeftInFront(tree, grid, identity, camera)[0]);
  // Orthographic: only the direction counts, wherever the eye is.
  camera.SetOrthographic(4.0f, -50.0f, 50.0f);
  camera.LookAt({100, 2, 2}, {90, 3, 2}, {0, 1, 0});
  EXPECT_EQ(BackToFront(tree, grid, identity, camera, Order::Bsp), (std::vector<unsigned>{0, 1}));
  camera.LookAt({-100, 2, 2}, {-90, 3, 2}, {0, 1, 0});
  EXPECT_EQ(BackToFront(tree, grid, identity, camera, Order::Bsp), (std::vector<unsigned>{1, 0}));
  // A mirror in the model matrix swaps the sides.
  const glm::mat4 mirror = glm::scale(glm::mat4(1.0f), {-1.0f, 1.0f, 1.0f});
  EXPECT_EQ(BackToFront(tree, grid, mirror, camera, Order::Bsp), (std::vector<unsigned>{0, 1}));
}

TEST(VisibilityOrder, orderNamesRoundTrip) {
  EXPECT_EQ(OrderFromName("bsp"), Order::Bsp);
  EXPECT_EQ(OrderFromName("centroid"), Order::Centroid);
  EXPECT_EQ(OrderFromName("BSP"), std::nullopt);
  EXPECT_EQ(OrderFromName(""), std::nullopt);
  EXPECT_STREQ(OrderName(Order::Bsp), "bsp");
  EXPECT_STREQ(OrderName(Order::Centroid), "centroid");
}

TEST(VisibilityOrder, centroidOrderSortsByDistanceFarthestFirst) {
  // 8 x 6 x 4 mm: cut x at 4, then each 4 x 6 x 4 half on y at 2.
  const KdTree tree = Decompose({8, 4, 4}, {1.0f, 1.5f, 1.0f}, 4);
  const Box grid(0, 0, 0, 8, 4, 4);
  Camera camera;
  camera.SetPerspective(0.8f, 0.1f, 100.0f);
  // Centres (2,1,2) (2,3,2) (6,1,2) (6,3,2); from (7,-5,2) they are 7.8, 9.4, 6.1 and 8.1 away.
  camera.LookAt({7, -5, 2}, {4, 2, 2}, {0, 0, 1});
  EXPECT_EQ(BackToFront(tree, grid, glm::mat4(1.0f), camera, Order::Centroid), (std::vector<unsigned>{1, 3, 0, 2}));
  // Equal distances go to the lower rank first: the eye above the middle of x.
  camera.LookAt({4, 2, 10}, {4, 2, 2}, {0, 1, 0});
  EXPECT_EQ(BackToFront(tree, grid, glm::mat4(1.0f), camera, Order::Centroid), (std::vector<unsigned>{0, 1, 2, 3}));
}

// Two equal halves: the eye is always nearer the centre on its own side, so
// centroid and bsp agree.
TEST(VisibilityOrder, centroidMatchesBspForTwoEqualHalves) {
  std::mt19937 rng(7);
  const glm::mat4 model = placement();
  const KdTree tree = Decompose(kSize, {1.0f, 1.2f, 1.5f}, 2);  // y cut at 18 of 36
  for (unsigned i = 0; i < 200; ++i) {
    const Viewpoint v = randomViewpoint(tree, kGrid, model, i, rng);
    if (v.description.find("on a split plane") != std::string::npos) continue;  // any order is right there
    EXPECT_EQ(BackToFront(tree, kGrid, model, *v.camera, Order::Centroid),
              BackToFront(tree, kGrid, model, *v.camera, Order::Bsp))
        << v.description;
  }
}

// The thesis' centroid order fails for unequal bricks seen from close by: 3
// ranks cut y at 12 of 36 voxels (rank 0, a thin slab), then the rest on z
// at 14. From just above the top face (z), over the thin slab and near the
// line where it meets the upper fat brick, the thin slab is in front of both
// others along rays, but the centroid order does not put it last.
TEST(VisibilityOrder, centroidOrderIsWrongForUnequalBricksSeenNearACorner) {
  const KdTree tree = Decompose({40, 36, 28}, {1.0f, 1.2f, 1.5f}, 3);
  const glm::mat4 model = placement();
  Camera camera;
  camera.SetPerspective(0.9f, 0.01f, 100.0f);
  const glm::vec3 corner = glm::vec3(model * glm::vec4(0.0f, -7.2f, 21.0f, 1.0f));
  const glm::vec3 out =
      glm::vec3(model * glm::vec4(0.0f, -7.2f, 21.0f, 1.0f) - model * glm::vec4(kGrid.Center(), 1.0f));
  camera.LookAt(corner + 0.35f * out, glm::vec3(model * glm::vec4(kGrid.Center(), 1.0f)), {0, 1, 0});
  std::mt19937 rng(5);
  const auto bsp = BackToFront(tree, kGrid, model, camera, Order::Bsp);
  const auto centroid = BackToFront(tree, kGrid, model, camera, Order::Centroid);
  EXPECT_EQ(bsp, (std::vector<unsigned>{1, 2, 0}));  // the thin slab in front, the lower fat brick at the back
  EXPECT_NE(centroid.back(), 0u) << orderText(centroid);
  EXPECT_FALSE(checkAlongRays(tree, kGrid, model, camera, bsp, 4000, rng).found);
  const Violation bad = checkAlongRays(tree, kGrid, model, camera, centroid, 4000, rng);
  EXPECT_TRUE(bad.found) << "centroid order " << orderText(centroid);
}

}  // namespace
}  // namespace aura
