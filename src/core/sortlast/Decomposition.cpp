#include "core/sortlast/Decomposition.h"

#include <string>

#include "aura/Error.h"

namespace aura {
namespace {

std::string dims(glm::uvec3 v) { return std::to_string(v.x) + "x" + std::to_string(v.y) + "x" + std::to_string(v.z); }

// The physically longest axis that can still be cut (at least 2 voxels);
// 3 when there is none. Strict comparison keeps the first of equal axes.
unsigned longestAxis(glm::uvec3 extent, glm::vec3 spacing) {
  unsigned best = 3;
  double bestLength = 0.0;
  for (unsigned a = 0; a < 3; ++a) {
    if (extent[a] < 2) continue;
    const double length = double(extent[a]) * double(spacing[a]);
    if (best == 3 || length > bestLength) {
      best = a;
      bestLength = length;
    }
  }
  return best;
}

struct Builder {
  glm::uvec3 size;
  glm::vec3 spacing;
  unsigned n;
  std::vector<KdNode>& nodes;
  std::vector<Brick>& bricks;
  std::vector<unsigned>& leaves;

  void build(glm::uvec3 lo, glm::uvec3 hi, unsigned firstRank, unsigned ranks, unsigned parent) {
    const unsigned index = unsigned(nodes.size());
    KdNode node;
    node.lo = lo;
    node.hi = hi;
    node.firstRank = firstRank;
    node.ranks = ranks;
    node.parent = parent;
    nodes.push_back(node);
    if (ranks == 1) {
      bricks[firstRank] = Brick{firstRank, lo, hi};
      leaves[firstRank] = index;
      return;
    }
    const glm::uvec3 extent = hi - lo;
    const unsigned axis = longestAxis(extent, spacing);
    if (axis == 3)
      throw UsageError("aura::Decompose(): cannot split " + dims(size) + " voxels into " + std::to_string(n) +
                       " bricks (a 1x1x1 brick would go to " + std::to_string(ranks) + " ranks)");
    // Cut in proportion to the ranks on each side, rounding half up, so each
    // rank gets its share of the node to within half a voxel slab. Since
    // left/ranks lies in [1/3, 1/2] and extent >= 2, both sides keep a voxel.
    const unsigned left = ranks / 2;
    const unsigned long long s = extent[axis];
    const unsigned cut = unsigned((2 * s * left + ranks) / (2ull * ranks));
    nodes[index].axis = axis;
    nodes[index].split = lo[axis] + cut;

    glm::uvec3 leftHi = hi, rightLo = lo;
    leftHi[axis] = rightLo[axis] = lo[axis] + cut;
    nodes[index].left = unsigned(nodes.size());
    build(lo, leftHi, firstRank, left, index);
    nodes[index].right = unsigned(nodes.size());
    build(rightLo, hi, firstRank + left, ranks - left, index);
  }
};

}  // namespace

KdTree Decompose(glm::uvec3 size, glm::vec3 spacing, unsigned n) {
  AURA_ASSERT(n >= 1, "aura::Decompose(): need at least one rank");
  AURA_ASSERT(glm::all(glm::greaterThan(size, glm::uvec3(0u))),
              "aura::Decompose(): volume size " + dims(size) + " has an empty axis");
  AURA_ASSERT(
      glm::all(glm::greaterThan(spacing, glm::vec3(0.0f))) && glm::all(glm::lessThan(spacing, glm::vec3(3e38f))),
      "aura::Decompose(): voxel spacing must be positive and finite");
  KdTree tree;
  tree.size_ = size;
  tree.nodes_.reserve(2 * std::size_t(n) - 1);
  tree.bricks_.resize(n);
  tree.leaves_.resize(n);
  Builder builder{size, spacing, n, tree.nodes_, tree.bricks_, tree.leaves_};
  builder.build(glm::uvec3(0u), size, 0, n, KdNode::kNone);
  return tree;
}

}  // namespace aura
