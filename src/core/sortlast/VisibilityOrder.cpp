#include "core/sortlast/VisibilityOrder.h"

#include <algorithm>
#include <numeric>

#include "aura/Camera.h"

namespace aura {
namespace {

// The camera in the grid's object space. Affine maps keep planes planes and
// sides sides, so deciding there is the same as deciding in the world.
struct ObjectView {
  bool orthographic;
  glm::dvec3 eye;
  glm::dvec3 direction;
};

glm::dvec3 worldDirection(const Camera& camera) { return glm::dvec3(glm::normalize(camera.Center() - camera.Eye())); }

ObjectView objectView(const glm::mat4& model, const Camera& camera) {
  const glm::dmat4 inverse = glm::inverse(glm::dmat4(model));
  return {camera.GetProjection() == Camera::Projection::Orthographic,
          glm::dvec3(inverse * glm::dvec4(glm::dvec3(camera.Eye()), 1.0)),
          glm::dmat3(inverse) * worldDirection(camera)};
}

// Object coordinate of voxel boundary i on axis a.
double gridCoordinate(const Box& grid, glm::uvec3 size, unsigned a, double i) {
  return double(grid.min[a]) + i / double(size[a]) * (double(grid.max[a]) - double(grid.min[a]));
}

bool leftInFront(const KdTree& tree, const Box& grid, const ObjectView& view, const KdNode& node) {
  const unsigned a = node.axis;
  // The left child lies towards grid.min; `upward` says whether that is
  // towards smaller object coordinates.
  const double upward = double(grid.max[a]) - double(grid.min[a]);
  if (view.orthographic) return view.direction[a] * upward > 0.0;
  const double plane = gridCoordinate(grid, tree.Size(), a, node.split);
  return (view.eye[a] - plane) * upward < 0.0;
}

void farSideFirst(const KdTree& tree, const std::vector<bool>& front, unsigned index, std::vector<unsigned>& out) {
  const KdNode& node = tree.Nodes()[index];
  if (node.IsLeaf()) {
    out.push_back(node.firstRank);
    return;
  }
  const bool left = front[index];
  farSideFirst(tree, front, left ? node.right : node.left, out);
  farSideFirst(tree, front, left ? node.left : node.right, out);
}

}  // namespace

std::optional<Order> OrderFromName(std::string_view name) {
  if (name == "bsp") return Order::Bsp;
  if (name == "centroid") return Order::Centroid;
  return std::nullopt;
}

const char* OrderName(Order order) { return order == Order::Bsp ? "bsp" : "centroid"; }

std::vector<bool> LeftInFront(const KdTree& tree, const Box& gridBox, const glm::mat4& model, const Camera& camera) {
  const ObjectView view = objectView(model, camera);
  std::vector<bool> front(tree.Nodes().size(), false);
  for (std::size_t i = 0; i < front.size(); ++i) {
    const KdNode& node = tree.Nodes()[i];
    if (!node.IsLeaf()) front[i] = leftInFront(tree, gridBox, view, node);
  }
  return front;
}

std::vector<unsigned> BackToFront(const KdTree& tree, const Box& gridBox, const glm::mat4& model, const Camera& camera,
                                  Order order) {
  std::vector<unsigned> ranks;
  ranks.reserve(tree.Ranks());
  if (order == Order::Bsp) {
    // Convex cells on the far side of a plane never occlude the near side
    // (Fuchs et al. 1980), so far-first at every split is exact anywhere.
    farSideFirst(tree, LeftInFront(tree, gridBox, model, camera), 0, ranks);
    return ranks;
  }
  // Distances in world units, as the thesis measures them; an orthographic
  // eye is at infinity, so there the depth along the view direction counts.
  const glm::dmat4 m(model);
  const glm::dvec3 eye(camera.Eye()), direction = worldDirection(camera);
  const bool orthographic = camera.GetProjection() == Camera::Projection::Orthographic;
  std::vector<double> distance(tree.Ranks());
  for (const Brick& b : tree.Bricks()) {
    glm::dvec3 centre;
    for (unsigned a = 0; a < 3; ++a)
      centre[a] = gridCoordinate(gridBox, tree.Size(), a, 0.5 * (double(b.lo[a]) + double(b.hi[a])));
    const glm::dvec3 world(m * glm::dvec4(centre, 1.0));
    distance[b.rank] = orthographic ? glm::dot(world - eye, direction) : glm::length(world - eye);
  }
  ranks.resize(tree.Ranks());
  std::iota(ranks.begin(), ranks.end(), 0u);
  std::stable_sort(ranks.begin(), ranks.end(), [&](unsigned a, unsigned b) { return distance[a] > distance[b]; });
  return ranks;
}

}  // namespace aura
