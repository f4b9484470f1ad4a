// Sort-last brick decomposition: a k-d tree over a volume's voxel grid that
// gives each of n ranks one brick.
#pragma once

#include <glm/glm.hpp>
#include <vector>

namespace aura {

class VoxelWork;

// A balanced cut leaves every rank at least this many voxel layers across
// each axis it cuts (where the node is thick enough): a thinner brick would
// be mostly ghost voxels.
constexpr unsigned kMinBalancedThickness = 4;

// The voxels [lo, hi) that one rank renders.
struct Brick {
  unsigned rank = 0;
  glm::uvec3 lo{0u}, hi{0u};

  glm::uvec3 Size() const { return hi - lo; }
  bool operator==(const Brick&) const = default;
};

// A node of the k-d tree: the voxels [lo, hi) shared by the ranks
// [firstRank, firstRank + ranks). An inner node splits on `axis` at voxel
// boundary `split`: voxels below it go to `left` (the first ranks/2 ranks),
// the rest to `right`.
struct KdNode {
  static constexpr unsigned kNone = ~0u;

  glm::uvec3 lo{0u}, hi{0u};
  unsigned firstRank = 0, ranks = 1;
  unsigned axis = 0, split = 0;                          // inner nodes only
  unsigned parent = kNone, left = kNone, right = kNone;  // indices into KdTree::Nodes()

  bool IsLeaf() const { return left == kNone; }
};

// The tree made by Decompose(). Node 0 is the root; a parent comes before its
// children; leaf r (in left-to-right order) holds rank r.
class KdTree {
 public:
  glm::uvec3 Size() const { return size_; }
  unsigned Ranks() const { return unsigned(bricks_.size()); }
  const std::vector<KdNode>& Nodes() const { return nodes_; }
  const KdNode& Root() const { return nodes_.front(); }
  const std::vector<Brick>& Bricks() const { return bricks_; }  // indexed by rank
  const Brick& BrickOf(unsigned rank) const { return bricks_.at(rank); }
  unsigned LeafOf(unsigned rank) const { return leaves_.at(rank); }  // node index

 private:
  friend struct KdTreeBuilder;
  glm::uvec3 size_{0u};
  std::vector<KdNode> nodes_;
  std::vector<Brick> bricks_;
  std::vector<unsigned> leaves_;
};

// Splits the voxel grid `size` (voxel spacing `spacing`, both > 0) for n
// ranks: each node is cut on its physically longest axis (voxels * spacing;
// ties go to x, then y, then z; axes one voxel thick are never cut) at voxel
// boundary lo + round(extent * (ranks/2) / ranks), the left side taking
// ranks/2 ranks and the right the rest. With n a power of two every cut
// halves its node, and leaves 2k and 2k+1 are siblings. Throws UsageError
// for n = 0 or when some brick would be left without a voxel.
KdTree Decompose(glm::uvec3 size, glm::vec3 spacing, unsigned n);

// The same tree (nodes, ranks, parents and children; axes by the node's
// physical extent) with each cut where the left ranks get their share of
// the node's work (VoxelWork) instead of its voxels: the voxel plane that
// comes nearest (of equally near ones, the one nearest Decompose()'s), each
// side keeping kMinBalancedThickness layers per rank; a node without work or
// too thin for that is cut as Decompose() cuts it.
// Integer arithmetic only: every rank computes the same cuts.
KdTree Decompose(const VoxelWork& work, glm::vec3 spacing, unsigned n);

// The largest brick's work over the mean (1 when there is no work): what
// rendering with `tree` under `work` is predicted to lose to the slowest rank.
double PredictedImbalance(const KdTree& tree, const VoxelWork& work);

}  // namespace aura
