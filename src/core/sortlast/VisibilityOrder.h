// Sort-last visibility: the order in which the bricks' images are composited,
// computed by every rank alone from the camera (no messages).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <string_view>
#include <vector>

#include "aura/Fwd.h"
#include "aura/Math.h"
#include "core/sortlast/Decomposition.h"

namespace aura {

// bsp: the k-d tree traversed far side first at every split plane, exact
// for every viewpoint. centroid: the thesis' method (4.2.1), bricks sorted by
// the distance from the eye to their centre, farthest first; wrong for some
// viewpoints.
enum class Order : std::uint8_t { Bsp, Centroid };

std::optional<Order> OrderFromName(std::string_view name);  // "bsp", "centroid"; nullopt otherwise
const char* OrderName(Order order);

// For each node of the tree (by index), whether its left child (the voxels
// below the split) is nearer the eye than its right child: the eye lies on
// the left child's side of the split plane (perspective), or the view
// direction points from the left child to the right one (orthographic). An
// eye on the plane, or a view direction along it, counts as right in front;
// either order is then exact. False for leaves. `gridBox` is where the voxel
// grid lies in object space (GridBox() of the whole cube), `model` places it
// in the world (the geometry's world matrix, affine and invertible).
std::vector<bool> LeftInFront(const KdTree& tree, const Box& gridBox, const glm::mat4& model, const Camera& camera);

// The ranks, back to front (composite them in this order with "over").
// Ties of the centroid order go to the lower rank first.
std::vector<unsigned> BackToFront(const KdTree& tree, const Box& gridBox, const glm::mat4& model, const Camera& camera,
                                  Order order);

}  // namespace aura
