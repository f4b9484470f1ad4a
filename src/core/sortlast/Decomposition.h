// Sort-last brick decomposition: a k-d tree over a volume's voxel grid that
// gives each of n ranks one brick.
#pragma once

#include <glm/glm.hpp>
#include <vector>

namespace aura {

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
  friend KdTree Decompose(glm::uvec3 size, glm::vec3 spacing, unsigned n);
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

}  // namespace aura
