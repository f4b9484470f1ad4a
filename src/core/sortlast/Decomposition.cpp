#include "core/sortlast/Decomposition.h"

#include <algorithm>
#include <string>

#include "aura/Error.h"
#include "core/sortlast/VoxelWork.h"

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

// The cut (voxels from lo) that gives the left side's `left` of `ranks` its
// share of the work best, each side keeping kMinBalancedThickness voxels per
// rank; of equally good cuts the one nearest `even`. `even` when the node is
// too thin for that or holds no work.
unsigned balancedCut(const std::vector<std::uint64_t>& layers, unsigned left, unsigned ranks, unsigned even) {
  const unsigned extent = unsigned(layers.size());
  if (extent < kMinBalancedThickness * ranks) return even;
  std::uint64_t total = 0;
  for (std::uint64_t l : layers) total += l;
  if (total == 0) return even;
  const unsigned first = kMinBalancedThickness * left, last = extent - kMinBalancedThickness * (ranks - left);
  // Compare prefix x ranks with total x left: integers, so every rank agrees.
  const auto error = [&](std::uint64_t prefix) {
    const std::uint64_t a = prefix * ranks, b = total * left;
    return a > b ? a - b : b - a;
  };
  const auto distance = [&](unsigned c) { return c > even ? c - even : even - c; };
  std::uint64_t prefix = 0;
  for (unsigned c = 0; c < first; ++c) prefix += layers[c];
  unsigned best = first;
  std::uint64_t bestError = error(prefix);
  for (unsigned c = first + 1; c <= last; ++c) {
    prefix += layers[c - 1];
    const std::uint64_t e = error(prefix);
    if (e < bestError || (e == bestError && distance(c) < distance(best))) {
      best = c;
      bestError = e;
    }
  }
  return best;
}

}  // namespace

// Builds the tree; KdTree's friend.
struct KdTreeBuilder {
  glm::uvec3 size;
  glm::vec3 spacing;
  unsigned n;
  const VoxelWork* work;  // null: cut by voxel count
  std::vector<KdNode>& nodes;
  std::vector<Brick>& bricks;
  std::vector<unsigned>& leaves;

  static KdTree Make(glm::uvec3 size, glm::vec3 spacing, unsigned n, const VoxelWork* work) {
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
    KdTreeBuilder builder{size, spacing, n, work, tree.nodes_, tree.bricks_, tree.leaves_};
    builder.build(glm::uvec3(0u), size, 0, n, KdNode::kNone);
    return tree;
  }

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
    // Even: in proportion to the ranks on each side, rounding half up, so each
    // rank gets its share of the node to within half a voxel slab. Since
    // left/ranks lies in [1/3, 1/2] and extent >= 2, both sides keep a voxel.
    // Balanced: the same share of the node's work instead.
    const unsigned left = ranks / 2;
    const unsigned long long s = extent[axis];
    const unsigned even = unsigned((2 * s * left + ranks) / (2ull * ranks));
    const unsigned cut = work ? balancedCut(work->Layers(lo, hi, axis), left, ranks, even) : even;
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

KdTree Decompose(glm::uvec3 size, glm::vec3 spacing, unsigned n) {
  return KdTreeBuilder::Make(size, spacing, n, nullptr);
}

KdTree Decompose(const VoxelWork& work, glm::vec3 spacing, unsigned n) {
  return KdTreeBuilder::Make(work.Size(), spacing, n, &work);
}

double PredictedImbalance(const KdTree& tree, const VoxelWork& work) {
  AURA_ASSERT(tree.Size() == work.Size(), "aura::PredictedImbalance(): the tree is of a " + dims(tree.Size()) +
                                              " volume, the work of a " + dims(work.Size()) + " one");
  std::uint64_t total = 0, most = 0;
  for (const Brick& b : tree.Bricks()) {
    const std::uint64_t w = work.In(b.lo, b.hi);
    total += w;
    most = std::max(most, w);
  }
  return total == 0 ? 1.0 : double(most) * double(tree.Ranks()) / double(total);
}

}  // namespace aura
