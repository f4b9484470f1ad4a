// The balanced k-d decomposition: VoxelWork counts the voxels the transfer
// function leaves visible, and Decompose(work, ...) moves the cuts of the
// even tree so that every rank gets its share of that work; and
// CropSceneToBrick with Balance::Voxels or Blocks, which cuts again when the
// transfer function changes enough.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/sortlast/BrickCrop.h"
#include "core/sortlast/Decomposition.h"
#include "core/scene/Sampling.h"
#include "core/sortlast/VoxelWork.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

const glm::uvec3 kSize(64, 48, 40);
const glm::vec3 kSpacing(1.0f, 1.0f, 1.2f);

// Lopsided: a dense ball in the (-x, -y) corner and a thin plate at high x,
// in a clear background (0.1). Under transfer() only values above 0.3 show.
float value(unsigned x, unsigned y, unsigned z) {
  const glm::vec3 d = glm::vec3(x, y, z) - glm::vec3(10, 9, 20);
  if (glm::dot(d, d) < 81.0f) return 0.8f;
  if (x >= 44 && z >= 28 && z < 32) return 0.6f;
  return 0.1f;
}

Texture volume(Texture::Format format = Texture::Format::R16) {
  Texture t(format, kSize.x, kSize.y, kSize.z);
  t.SetSpacing(kSpacing);
  for (unsigned z = 0; z < kSize.z; ++z)
    for (unsigned y = 0; y < kSize.y; ++y)
      for (unsigned x = 0; x < kSize.x; ++x) t.Pixel(Color(value(x, y, z)), x, y, z);
  return t;
}

TransferFunction transfer() {
  return TransferFunction(
      {{0.0f, {0, 0, 0, 0}}, {0.3f, {0, 0, 0, 0}}, {0.5f, {1, 0.5f, 0, 0.3f}}, {1.0f, {1, 1, 1, 0.8f}}}, true);
}

std::uint64_t visibleIn(glm::uvec3 lo, glm::uvec3 hi) {
  std::uint64_t n = 0;
  for (unsigned z = lo.z; z < hi.z; ++z)
    for (unsigned y = lo.y; y < hi.y; ++y)
      for (unsigned x = lo.x; x < hi.x; ++x) n += value(x, y, z) > 0.3f ? 1 : 0;
  return n;
}

unsigned long long voxels(glm::uvec3 s) { return 1ull * s.x * s.y * s.z; }

TEST(VoxelWork, countsTheVoxelsTheTransferFunctionShowsInEveryFormat) {
  const std::uint64_t expected = visibleIn(glm::uvec3(0), kSize);
  ASSERT_GT(expected, 2000u);
  for (Texture::Format f : {Texture::Format::R8, Texture::Format::R16, Texture::Format::R32F}) {
    const VoxelWork work(volume(f), transfer());
    EXPECT_EQ(work.Size(), kSize);
    EXPECT_EQ(work.In(glm::uvec3(0), kSize), expected) << "format " << int(f);
  }
  const VoxelWork work(volume(), transfer());
  const glm::uvec3 lo(3, 5, 18), hi(40, 30, 33);
  EXPECT_EQ(work.In(lo, hi), visibleIn(lo, hi));
  for (unsigned a = 0; a < 3; ++a) {
    const std::vector<std::uint64_t> layers = work.Layers(lo, hi, a);
    ASSERT_EQ(layers.size(), hi[a] - lo[a]);
    glm::uvec3 layerLo = lo, layerHi = hi;
    layerLo[a] = lo[a] + 7;
    layerHi[a] = lo[a] + 8;
    EXPECT_EQ(layers[7], visibleIn(layerLo, layerHi)) << "axis " << a;
  }
}

// By block, every voxel of a block that holds a visible voxel, or has one
// within a voxel of it, counts: what empty-space skipping samples.
TEST(VoxelWork, byBlockCountsTheBlocksEmptySpaceSkippingSamples) {
  Texture t(Texture::Format::R8, 20, 16, 9);
  ASSERT_EQ(SkipBlockSide(t.Size()), 2u);  // blocks 10 x 8 x 5, the last layer partial
  t.Pixel(Color(1.0f), 8, 3, 2);           // on the faces of x blocks 3 and 4, y 1 and 2, z 0 and 1
  t.Pixel(Color(1.0f), 19, 15, 8);         // in the partial corner block (9, 7, 4), next to (9, 7, 3)
  const VoxelWork voxels(t, transfer()), blocks(t, transfer(), VoxelWork::Unit::Block);
  EXPECT_EQ(voxels.In(glm::uvec3(0), t.Size()), 2u);
  EXPECT_EQ(blocks.In(glm::uvec3(0), t.Size()), 8u * 8u + 8u + 4u);
  EXPECT_EQ(blocks.In({6, 2, 0}, {10, 6, 4}), 64u);   // the eight blocks that read the first voxel
  EXPECT_EQ(blocks.In({0, 0, 0}, {6, 16, 9}), 0u);
  EXPECT_EQ(blocks.In({18, 14, 8}, {20, 16, 9}), 4u);  // 2 x 2 x 1 voxels
  EXPECT_EQ(blocks.In({18, 14, 6}, {20, 16, 8}), 8u);
}

TEST(VoxelWork, mapsDataUnitsThroughTheTexturesValueRange) {
  Texture t = volume();
  t.SetValueRange({-1000.0f, 3000.0f});  // normalized 0.3 is data value 200
  const TransferFunction hu({{0.0f, {0, 0, 0, 0}}, {200.0f, {0, 0, 0, 0}}, {3000.0f, {1, 1, 1, 1}}});
  EXPECT_EQ(VoxelWork(t, hu).In(glm::uvec3(0), kSize), visibleIn(glm::uvec3(0), kSize));
  const TransferFunction clear({{0.0f, {1, 1, 1, 0}}, {1.0f, {1, 1, 1, 0}}}, true);
  EXPECT_EQ(VoxelWork(t, clear).In(glm::uvec3(0), kSize), 0u);
}

void expectSameNodes(const KdTree& a, const KdTree& b, bool samePositions) {
  ASSERT_EQ(a.Nodes().size(), b.Nodes().size());
  for (std::size_t i = 0; i < a.Nodes().size(); ++i) {
    const KdNode &x = a.Nodes()[i], &y = b.Nodes()[i];
    EXPECT_EQ(x.firstRank, y.firstRank) << "node " << i;
    EXPECT_EQ(x.ranks, y.ranks) << "node " << i;
    EXPECT_EQ(x.parent, y.parent) << "node " << i;
    EXPECT_EQ(x.left, y.left) << "node " << i;
    EXPECT_EQ(x.right, y.right) << "node " << i;
    if (samePositions) {
      EXPECT_EQ(x.lo, y.lo) << "node " << i;
      EXPECT_EQ(x.hi, y.hi) << "node " << i;
      EXPECT_EQ(x.axis, y.axis) << "node " << i;
      EXPECT_EQ(x.split, y.split) << "node " << i;
    }
  }
  for (unsigned r = 0; r < a.Ranks(); ++r) EXPECT_EQ(a.LeafOf(r), b.LeafOf(r)) << "rank " << r;
}

// Only the cut positions move: nodes, ranks, parents and children are the
// even tree's, which the compositing plans (SwapPlanFromTree) rely on; the
// bricks still cover every voxel exactly once.
TEST(BalancedDecomposition, keepsTheTreeShapeAndCoversTheVolume) {
  const VoxelWork work(volume(), transfer());
  for (unsigned n = 1; n <= 16; ++n) {
    SCOPED_TRACE("n=" + std::to_string(n));
    const KdTree balanced = Decompose(work, kSpacing, n);
    expectSameNodes(balanced, Decompose(kSize, kSpacing, n), false);
    unsigned long long sum = 0;
    for (const Brick& a : balanced.Bricks()) {
      ASSERT_TRUE(glm::all(glm::lessThan(a.lo, a.hi)));
      sum += voxels(a.Size());
      for (const Brick& b : balanced.Bricks())
        if (a.rank < b.rank) {
          EXPECT_FALSE(glm::all(glm::lessThan(glm::max(a.lo, b.lo), glm::min(a.hi, b.hi))));
        }
    }
    EXPECT_EQ(sum, voxels(kSize));
  }
}

// Each cut is the best voxel plane the minimum thickness allows: none
// brings the left ranks' work nearer their share of the node's. Where the
// plane that crosses the share is allowed, the cut errs by at most half the
// work of the layer the share falls in.
TEST(BalancedDecomposition, eachCutGivesTheLeftRanksTheirShareWithinHalfALayer) {
  const VoxelWork work(volume(), transfer());
  unsigned free = 0, held = 0;
  for (unsigned n = 2; n <= 16; ++n) {
    SCOPED_TRACE("n=" + std::to_string(n));
    const KdTree tree = Decompose(work, kSpacing, n);
    for (const KdNode& node : tree.Nodes()) {
      if (node.IsLeaf()) continue;
      const unsigned a = node.axis, left = node.ranks / 2, extent = node.hi[a] - node.lo[a];
      if (extent < kMinBalancedThickness * node.ranks) continue;
      const std::vector<std::uint64_t> layers = work.Layers(node.lo, node.hi, a);
      std::vector<double> prefix(extent + 1, 0.0);
      for (unsigned i = 0; i < extent; ++i) prefix[i + 1] = prefix[i] + double(layers[i]);
      const double share = prefix[extent] * left / node.ranks;
      const unsigned first = kMinBalancedThickness * left, last = extent - kMinBalancedThickness * (node.ranks - left);
      const unsigned c = node.split - node.lo[a];
      ASSERT_GE(c, first);
      ASSERT_LE(c, last);
      for (unsigned other = first; other <= last; ++other)
        EXPECT_LE(std::abs(prefix[c] - share), std::abs(prefix[other] - share)) << "cut " << c << " vs " << other;
      unsigned crossing = 0;  // the layer the share falls in
      while (crossing + 1 < extent && prefix[crossing + 1] < share) ++crossing;
      if (crossing < first || crossing + 1 > last) {
        ++held;
        continue;
      }
      ++free;
      EXPECT_LE(std::abs(prefix[c] - share), 0.5 * double(layers[crossing]) + 1e-9) << "cut " << c;
    }
  }
  EXPECT_GT(free, 30u);  // most cuts are free to go where the work is
  EXPECT_GT(held, 0u);
}

TEST(BalancedDecomposition, dividesTheWorkWhereEvenCutsDoNot) {
  const VoxelWork work(volume(), transfer());
  for (unsigned n : {2u, 3u, 4u, 5u, 8u}) {
    const double even = PredictedImbalance(Decompose(kSize, kSpacing, n), work);
    const double balanced = PredictedImbalance(Decompose(work, kSpacing, n), work);
    std::printf("n=%u: predicted max/mean even %.3f, balanced %.3f\n", n, even, balanced);
    EXPECT_GT(even, balanced + 0.1) << "n=" << n << ": the volume must be lopsided";
    EXPECT_LE(balanced, 1.1) << "n=" << n;
  }
  EXPECT_EQ(PredictedImbalance(Decompose(kSize, kSpacing, 1), work), 1.0);
}

// Bricks keep kMinBalancedThickness layers across every axis they are cut on,
// even when nearly all the work lies in two layers (and a sprinkle beyond).
TEST(BalancedDecomposition, bricksKeepTheMinimumThickness) {
  Texture t(Texture::Format::R8, kSize.x, kSize.y, kSize.z);
  for (unsigned z = 0; z < kSize.z; ++z)
    for (unsigned y = 0; y < kSize.y; ++y)
      for (unsigned x = 0; x < kSize.x; ++x)
        if (x < 2 || (x + y + z) % 61 == 0) t.Pixel(Color(1.0f), x, y, z);
  const VoxelWork work(t, transfer());
  for (unsigned n = 2; n <= 8; ++n) {
    const KdTree tree = Decompose(work, kSpacing, n);
    EXPECT_NE(tree.Bricks(), Decompose(kSize, kSpacing, n).Bricks()) << "n=" << n;
    if (n <= 3) {
      EXPECT_EQ(tree.BrickOf(0).Size().x, kMinBalancedThickness) << "n=" << n << ": the thickness holds the cut back";
    }
    for (const Brick& b : tree.Bricks())
      for (unsigned a = 0; a < 3; ++a)
        if (b.Size()[a] < kSize[a]) {
          EXPECT_GE(b.Size()[a], kMinBalancedThickness) << "n=" << n << " rank " << b.rank;
        }
  }
}

TEST(BalancedDecomposition, isDeterministicAndEvenWithoutWork) {
  for (unsigned n : {3u, 8u}) {
    const KdTree a = Decompose(VoxelWork(volume(), transfer()), kSpacing, n);
    const Texture copy = volume();
    const KdTree b = Decompose(VoxelWork(copy, transfer()), kSpacing, n);
    expectSameNodes(a, b, true);
    EXPECT_EQ(a.Bricks(), b.Bricks());
    const TransferFunction clear({{0.0f, {1, 1, 1, 0}}, {1.0f, {1, 1, 1, 0}}}, true);
    const KdTree none = Decompose(VoxelWork(volume(), clear), kSpacing, n);
    expectSameNodes(none, Decompose(kSize, kSpacing, n), true);
  }
}

TEST(BalancedDecomposition, imbalanceOfAnotherVolumesTreeIsAUsageError) {
  const VoxelWork work(volume(), transfer());
  EXPECT_EQ(test::UsageErrorOf([&] { PredictedImbalance(Decompose({8, 8, 8}, kSpacing, 2), work); }),
            "aura::PredictedImbalance(): the tree is of a 8x8x8 volume, the work of a 64x48x40 one");
}

// ---------------------------------------------------------------------------
// Cropping with balance

const SamplingSettings kSampling{1.0f, 0};
const Box kBox(-0.5f, -0.375f, -0.375f, 0.5f, 0.375f, 0.375f);

// Shows only the plate (values near 0.6), not the ball (0.8).
TransferFunction plateOnly() {
  return TransferFunction({{0.0f, {0, 0, 0, 0}}, {0.5f, {0, 0, 0, 0}}, {0.6f, {1, 1, 1, 0.5f}}, {0.7f, {0, 0, 0, 0}}},
                          true);
}

struct Replica {
  std::unique_ptr<Scene> scene = std::make_unique<Scene>();
  std::shared_ptr<Geometry> geometry = std::make_shared<Geometry>("volume");
  std::shared_ptr<TransferFunction> tf;

  Replica(const std::shared_ptr<Texture>& texture, const TransferFunction& f)
      : tf(std::make_shared<TransferFunction>(f)) {
    geometry->AddShape(std::make_shared<VolumeCube>(kBox));
    geometry->SetAppearance(std::make_shared<Appearance>());
    geometry->GetAppearance()->AddTexture(texture);
    geometry->GetAppearance()->SetTransferFunction(tf);
    scene->AddGraph(geometry);
  }
  CroppedVolume Cut(unsigned rank, unsigned n, Balance balance = Balance::Voxels) {
    std::vector<CroppedVolume> v = CropSceneToBrick(*scene, rank, n, kSampling, balance);
    EXPECT_EQ(v.size(), 1u);
    return v.front();
  }
  std::shared_ptr<Texture> Crop() const { return geometry->GetAppearance()->Textures()[0]; }
};

TEST(BalancedCrop, everyRankCropsItsBrickOfTheBalancedTree) {
  const auto whole = std::make_shared<Texture>(volume());
  for (unsigned n : {3u, 4u}) {
    const KdTree expected = Decompose(VoxelWork(*whole, transfer()), kSpacing, n);
    for (unsigned rank = 0; rank < n; ++rank) {
      Replica replica(whole, transfer());
      const CroppedVolume v = replica.Cut(rank, n);
      EXPECT_EQ(v.tree.Bricks(), expected.Bricks());
      EXPECT_EQ(v.brick, expected.BrickOf(rank));
      EXPECT_EQ(replica.Crop()->Size(), v.view.cropHi - v.view.cropLo);
      const glm::uvec3 at = v.view.cropLo + glm::uvec3(1, 2, 3);
      EXPECT_EQ(replica.Crop()->Pixel(1, 2, 3), whole->Pixel(at.x, at.y, at.z));
      // Balance off keeps the even cuts whatever the transfer function.
      Replica even(whole, transfer());
      EXPECT_EQ(even.Cut(rank, n, Balance::Off).tree.Bricks(), Decompose(kSize, kSpacing, n).Bricks());
      Replica blocks(whole, transfer());
      EXPECT_EQ(blocks.Cut(rank, n, Balance::Blocks).tree.Bricks(),
                Decompose(VoxelWork(*whole, transfer(), VoxelWork::Unit::Block), kSpacing, n).Bricks());
    }
  }
}

// A transfer function change that the current cuts still divide within
// kRebalanceAbove leaves every brick and texture as it is.
TEST(BalancedCrop, aSmallTransferFunctionChangeKeepsTheCuts) {
  const auto whole = std::make_shared<Texture>(volume());
  Replica replica(whole, transfer());
  const CroppedVolume first = replica.Cut(1, 4);
  const auto shape = replica.geometry->Shapes()[0];
  const auto texture = replica.Crop();
  TransferFunction brighter = transfer();
  brighter.AddPoint(0.9f, {1, 1, 1, 0.9f});
  *replica.tf = brighter;
  ASSERT_LE(PredictedImbalance(first.tree, VoxelWork(*whole, brighter)), kRebalanceAbove);
  const CroppedVolume second = replica.Cut(1, 4);
  EXPECT_EQ(second.tree.Bricks(), first.tree.Bricks());
  EXPECT_EQ(replica.geometry->Shapes()[0], shape);
  EXPECT_EQ(replica.Crop(), texture);
}

// A change that would leave the cuts lopsided moves them on every rank alike,
// and a rank whose brick moved holds what a fresh crop under the new transfer
// function gives: the same brick, view and voxels.
TEST(BalancedCrop, aLargeTransferFunctionChangeCutsAgainOnEveryRank) {
  const auto whole = std::make_shared<Texture>(volume());
  constexpr unsigned n = 4;
  const KdTree before = Decompose(VoxelWork(*whole, transfer()), kSpacing, n);
  const KdTree after = Decompose(VoxelWork(*whole, plateOnly()), kSpacing, n);
  ASSERT_GT(PredictedImbalance(before, VoxelWork(*whole, plateOnly())), kRebalanceAbove);
  unsigned moved = 0;
  for (unsigned rank = 0; rank < n; ++rank) {
    SCOPED_TRACE("rank " + std::to_string(rank));
    Replica replica(whole, transfer());
    EXPECT_EQ(replica.Cut(rank, n).tree.Bricks(), before.Bricks());
    const auto texture = replica.Crop();
    *replica.tf = plateOnly();
    const CroppedVolume v = replica.Cut(rank, n);
    EXPECT_EQ(v.tree.Bricks(), after.Bricks());
    Replica fresh(whole, plateOnly());
    const CroppedVolume f = fresh.Cut(rank, n);
    EXPECT_EQ(v.brick, f.brick);
    EXPECT_EQ(v.view.box, f.view.box);
    EXPECT_EQ(v.view.textureBox, f.view.textureBox);
    EXPECT_EQ(replica.Crop()->Data(), fresh.Crop()->Data());
    EXPECT_EQ(replica.Crop()->Id(), whole->Id());
    if (before.BrickOf(rank) != after.BrickOf(rank)) {
      ++moved;
      EXPECT_NE(replica.Crop(), texture) << "a moved brick is cropped again";
    } else {
      EXPECT_EQ(replica.Crop(), texture);
    }
    // Cropping again under the same function changes nothing.
    const auto shape = replica.geometry->Shapes()[0];
    EXPECT_EQ(replica.Cut(rank, n).tree.Bricks(), after.Bricks());
    EXPECT_EQ(replica.geometry->Shapes()[0], shape);
  }
  EXPECT_GT(moved, 0u);
}

}  // namespace
}  // namespace aura
