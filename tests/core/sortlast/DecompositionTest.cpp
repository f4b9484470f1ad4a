#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "aura/Error.h"
#include "core/sortlast/Decomposition.h"

namespace aura {
namespace {

struct Volume {
  const char* name;
  glm::uvec3 size;
  glm::vec3 spacing;
};

const Volume kVolumes[] = {
    {"ct-head", {256, 256, 108}, {0.9570312f, 0.9570312f, 1.5f}},
    {"odd", {7, 5, 3}, {1.0f, 1.0f, 1.0f}},
    {"oracle", {40, 36, 28}, {1.0f, 1.2f, 1.5f}},
    {"cube", {64, 64, 64}, {1.0f, 1.0f, 1.0f}},
    {"prime", {31, 17, 13}, {0.7f, 1.3f, 2.1f}},
    {"thin", {97, 3, 2}, {1.0f, 5.0f, 9.0f}},
};

unsigned long long voxels(glm::uvec3 s) { return 1ull * s.x * s.y * s.z; }

// The physically longest axis with at least two voxels, first of equals.
unsigned expectedAxis(glm::uvec3 extent, glm::vec3 spacing) {
  unsigned best = 3;
  for (unsigned a = 0; a < 3; ++a)
    if (extent[a] >= 2 && (best == 3 || double(extent[a]) * spacing[a] > double(extent[best]) * spacing[best]))
      best = a;
  return best;
}

TEST(Decomposition, bricksCoverEveryVoxelExactlyOnce) {
  for (const Volume& v : kVolumes)
    for (unsigned n = 1; n <= 16; ++n) {
      SCOPED_TRACE(std::string(v.name) + " n=" + std::to_string(n));
      const KdTree tree = Decompose(v.size, v.spacing, n);
      ASSERT_EQ(tree.Ranks(), n);
      ASSERT_EQ(tree.Nodes().size(), 2 * n - 1);
      // Pairwise disjoint and summing to the whole: an exact cover.
      unsigned long long sum = 0;
      for (unsigned r = 0; r < n; ++r) {
        const Brick& a = tree.BrickOf(r);
        EXPECT_EQ(a.rank, r);
        ASSERT_TRUE(glm::all(glm::lessThan(a.lo, a.hi))) << "rank " << r;
        ASSERT_TRUE(glm::all(glm::lessThanEqual(a.hi, v.size))) << "rank " << r;
        sum += voxels(a.Size());
        for (unsigned s = r + 1; s < n; ++s) {
          const Brick& b = tree.BrickOf(s);
          const bool overlap = glm::all(glm::lessThan(glm::max(a.lo, b.lo), glm::min(a.hi, b.hi)));
          EXPECT_FALSE(overlap) << "ranks " << r << " and " << s;
        }
      }
      EXPECT_EQ(sum, voxels(v.size));
    }
}

TEST(Decomposition, smallVolumeCountsEveryVoxelOnce) {
  const glm::uvec3 size(7, 5, 3);
  for (unsigned n = 1; n <= 16; ++n) {
    const KdTree tree = Decompose(size, glm::vec3(1.0f), n);
    std::vector<int> owner(voxels(size), -1);
    for (const Brick& b : tree.Bricks())
      for (unsigned z = b.lo.z; z < b.hi.z; ++z)
        for (unsigned y = b.lo.y; y < b.hi.y; ++y)
          for (unsigned x = b.lo.x; x < b.hi.x; ++x) {
            int& o = owner[(z * size.y + y) * size.x + x];
            EXPECT_EQ(o, -1) << "n=" << n << " voxel " << x << "," << y << "," << z << " owned twice";
            o = int(b.rank);
          }
    EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0) << "n=" << n;
  }
}

// Each cut gives both sides their share of the node to within half a voxel
// slab (the node's cross-section at the cut).
TEST(Decomposition, cutsAreProportionalToTheRanksOnEachSide) {
  for (const Volume& v : kVolumes)
    for (unsigned n = 1; n <= 16; ++n) {
      SCOPED_TRACE(std::string(v.name) + " n=" + std::to_string(n));
      const KdTree tree = Decompose(v.size, v.spacing, n);
      for (const KdNode& node : tree.Nodes()) {
        if (node.IsLeaf()) {
          EXPECT_EQ(node.ranks, 1u);
          continue;
        }
        const KdNode& left = tree.Nodes()[node.left];
        const KdNode& right = tree.Nodes()[node.right];
        EXPECT_EQ(left.ranks, node.ranks / 2);
        EXPECT_EQ(right.ranks, node.ranks - node.ranks / 2);
        EXPECT_EQ(left.firstRank, node.firstRank);
        EXPECT_EQ(right.firstRank, node.firstRank + left.ranks);
        const unsigned a = node.axis;
        const double extent = node.hi[a] - node.lo[a];
        const double ideal = extent * left.ranks / node.ranks;
        EXPECT_LE(std::abs(double(left.hi[a] - left.lo[a]) - ideal), 0.5) << "node at axis " << a;
        EXPECT_EQ(left.hi[a], node.split);
        EXPECT_EQ(right.lo[a], node.split);
      }
      // Each cut errs by at most half its slab, shared among the ranks of
      // the side: so a leaf's count is the ideal share within the sum, over
      // its ancestors, of half the ancestor's slab over the ranks below it.
      const double share = double(voxels(v.size)) / n;
      for (unsigned r = 0; r < n; ++r) {
        double bound = 0.0;
        for (unsigned i = tree.LeafOf(r); tree.Nodes()[i].parent != KdNode::kNone; i = tree.Nodes()[i].parent) {
          const KdNode& parent = tree.Nodes()[tree.Nodes()[i].parent];
          const glm::uvec3 e = parent.hi - parent.lo;
          const double slab = double(voxels(e)) / e[parent.axis];
          bound += 0.5 * slab / tree.Nodes()[i].ranks;
        }
        EXPECT_LE(std::abs(double(voxels(tree.BrickOf(r).Size())) - share), bound + 1e-9) << "rank " << r;
      }
    }
}

TEST(Decomposition, powersOfTwoGiveBricksWithinOneVoxelOfEachOther) {
  for (const Volume& v : kVolumes)
    for (unsigned n : {2u, 4u, 8u, 16u}) {
      SCOPED_TRACE(std::string(v.name) + " n=" + std::to_string(n));
      const KdTree tree = Decompose(v.size, v.spacing, n);
      // Siblings differ by at most one voxel slab along their split.
      for (const KdNode& node : tree.Nodes()) {
        if (node.IsLeaf()) continue;
        const KdNode& left = tree.Nodes()[node.left];
        const KdNode& right = tree.Nodes()[node.right];
        const unsigned a = node.axis;
        const int diff = int(left.hi[a] - left.lo[a]) - int(right.hi[a] - right.lo[a]);
        EXPECT_LE(std::abs(diff), 1);
      }
    }
  // A cube halves into equal bricks.
  const KdTree cube = Decompose({64, 64, 64}, glm::vec3(1.0f), 8);
  for (const Brick& b : cube.Bricks()) EXPECT_EQ(b.Size(), glm::uvec3(32, 32, 32));
}

TEST(Decomposition, splitAxisFollowsThePhysicalSize) {
  for (const Volume& v : kVolumes)
    for (unsigned n = 2; n <= 16; ++n) {
      const KdTree tree = Decompose(v.size, v.spacing, n);
      for (const KdNode& node : tree.Nodes()) {
        if (node.IsLeaf()) continue;
        EXPECT_EQ(node.axis, expectedAxis(node.hi - node.lo, v.spacing)) << v.name << " n=" << n;
      }
    }
  // 100 voxels of 3 mm beat 100 of 1 mm; equal lengths go to x, then y.
  EXPECT_EQ(Decompose({100, 100, 100}, {1, 1, 3}, 2).Root().axis, 2u);
  EXPECT_EQ(Decompose({100, 100, 100}, {1, 1, 1}, 2).Root().axis, 0u);
  EXPECT_EQ(Decompose({10, 20, 20}, {1, 1, 1}, 2).Root().axis, 1u);
  // The CT: x and y are equally long (256 * 0.957 = 245 mm), z is 162 mm.
  const KdTree ct = Decompose({256, 256, 108}, {0.9570312f, 0.9570312f, 1.5f}, 3);
  EXPECT_EQ(ct.BrickOf(0), (Brick{0, {0, 0, 0}, {85, 256, 108}}));
  EXPECT_EQ(ct.BrickOf(1), (Brick{1, {85, 0, 0}, {256, 128, 108}}));
  EXPECT_EQ(ct.BrickOf(2), (Brick{2, {85, 128, 0}, {256, 256, 108}}));
}

TEST(Decomposition, leavesTwoKAndTwoKPlusOneAreSiblings) {
  for (const Volume& v : kVolumes)
    for (unsigned n : {2u, 4u, 8u, 16u}) {
      const KdTree tree = Decompose(v.size, v.spacing, n);
      for (unsigned k = 0; 2 * k + 1 < n; ++k) {
        const KdNode& a = tree.Nodes()[tree.LeafOf(2 * k)];
        const KdNode& b = tree.Nodes()[tree.LeafOf(2 * k + 1)];
        ASSERT_NE(a.parent, KdNode::kNone);
        EXPECT_EQ(a.parent, b.parent) << v.name << " n=" << n << " k=" << k;
        const KdNode& parent = tree.Nodes()[a.parent];
        EXPECT_EQ(parent.left, tree.LeafOf(2 * k));
        EXPECT_EQ(parent.right, tree.LeafOf(2 * k + 1));
      }
    }
  // Leaves in left-to-right order hold ranks 0..n-1.
  const KdTree tree = Decompose({40, 36, 28}, {1.0f, 1.2f, 1.5f}, 5);
  for (unsigned r = 0; r < 5; ++r) {
    const KdNode& leaf = tree.Nodes()[tree.LeafOf(r)];
    EXPECT_TRUE(leaf.IsLeaf());
    EXPECT_EQ(leaf.firstRank, r);
    EXPECT_EQ(leaf.lo, tree.BrickOf(r).lo);
    EXPECT_EQ(leaf.hi, tree.BrickOf(r).hi);
  }
}

TEST(Decomposition, oneRankOwnsTheWholeVolume) {
  const KdTree tree = Decompose({7, 5, 3}, glm::vec3(1.0f), 1);
  ASSERT_EQ(tree.Nodes().size(), 1u);
  EXPECT_TRUE(tree.Root().IsLeaf());
  EXPECT_EQ(tree.BrickOf(0), (Brick{0, {0, 0, 0}, {7, 5, 3}}));
}

TEST(Decomposition, badArgumentsAreUsageErrorsWithExactMessages) {
  const auto message = [](glm::uvec3 size, glm::vec3 spacing, unsigned n) -> std::string {
    try {
      Decompose(size, spacing, n);
    } catch (const UsageError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(message({7, 5, 3}, glm::vec3(1.0f), 0), "aura::Decompose(): need at least one rank");
  // 9 voxels, but the 3-wide side of the first cut gets 4 ranks.
  EXPECT_EQ(message({3, 3, 1}, glm::vec3(1.0f), 8),
            "aura::Decompose(): cannot split 3x3x1 voxels into 8 bricks (a 1x1x1 brick would go to 2 ranks)");
  EXPECT_EQ(message({2, 1, 1}, glm::vec3(1.0f), 3),
            "aura::Decompose(): cannot split 2x1x1 voxels into 3 bricks (a 1x1x1 brick would go to 2 ranks)");
  EXPECT_EQ(message({7, 0, 3}, glm::vec3(1.0f), 2), "aura::Decompose(): volume size 7x0x3 has an empty axis");
  EXPECT_EQ(message({7, 5, 3}, {1.0f, 0.0f, 1.0f}, 2), "aura::Decompose(): voxel spacing must be positive and finite");
  // As many ranks as voxels along a line works: one voxel each.
  const KdTree line = Decompose({16, 1, 1}, glm::vec3(1.0f), 16);
  for (const Brick& b : line.Bricks()) EXPECT_EQ(b.Size(), glm::uvec3(1, 1, 1));
}

}  // namespace
}  // namespace aura
