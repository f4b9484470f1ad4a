// Binary swap's plans and schedule: every pixel ends at exactly one rank,
// extra ranks fold into a neighbour in the order, the tree plan follows the
// k-d decomposition, and broken plans are rejected by name.
#include "core/compositing/SwapPlan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "aura/Error.h"
#include "core/sortlast/Decomposition.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

unsigned largestPowerOfTwo(unsigned n) {
  unsigned p = 1;
  while (p * 2 <= n) p *= 2;
  return p;
}

std::vector<int> positions(const std::vector<int>& order) {
  std::vector<int> pos(order.size());
  for (std::size_t q = 0; q < order.size(); ++q) pos[std::size_t(order[q])] = int(q);
  return pos;
}

TEST(SwapPlan, scheduleGivesEveryPixelToExactlyOneRank) {
  std::mt19937 rng(11);
  for (int n = 1; n <= 16; ++n) {
    const unsigned p = largestPowerOfTwo(unsigned(n));
    const std::vector<int> tree = test::TreeOrder(n, rng), shuffled = test::ShuffledOrder(n, rng);
    const SwapPlan plans[] = {SwapPlanFromTree(tree), SwapPlanFromOrder(shuffled)};
    for (const SwapPlan& plan : plans)
      for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{64u, 48u}, std::pair{3u, 100u}}) {
        std::vector<int> owners(std::size_t(w) * h, 0);
        int extras = 0;
        for (int r = 0; r < n; ++r) {
          const SwapSchedule s = BinarySwapSchedule(plan, r, w, h);
          if (s.extra) {
            ++extras;
            EXPECT_TRUE(s.tile.Empty()) << "n " << n << " rank " << r;
            EXPECT_TRUE(s.rounds.empty());
            continue;
          }
          EXPECT_EQ(s.rounds.size(), std::size_t(std::countr_zero(p))) << "n " << n;
          for (unsigned y = s.tile.y; y < s.tile.y + s.tile.h; ++y)
            for (unsigned x = s.tile.x; x < s.tile.x + s.tile.w; ++x) ++owners[std::size_t(y) * w + x];
        }
        EXPECT_EQ(extras, n - int(p)) << "n " << n;
        for (std::size_t i = 0; i < owners.size(); ++i)
          ASSERT_EQ(owners[i], 1) << "n " << n << ", " << w << "x" << h << ", pixel " << i;
      }
  }
}

TEST(SwapPlan, splitsAlternateXThenYAndKeepThinImagesBalanced) {
  std::vector<int> order(8);
  std::iota(order.begin(), order.end(), 0);
  const SwapPlan plan = SwapPlanFromTree(order);
  const SwapSchedule s = BinarySwapSchedule(plan, 0, 64, 48);
  ASSERT_EQ(s.rounds.size(), 3u);
  EXPECT_EQ(s.rounds[0].keep, (Region{0, 0, 32, 48}));
  EXPECT_EQ(s.rounds[0].send, (Region{32, 0, 32, 48}));
  EXPECT_EQ(s.rounds[1].keep, (Region{0, 0, 32, 24}));
  EXPECT_EQ(s.rounds[2].keep, (Region{0, 0, 16, 24}));
  EXPECT_EQ(BinarySwapSchedule(plan, 7, 64, 48).tile, (Region{48, 24, 16, 24}));
  // A one-pixel-wide image is split on y only, so no tile is empty.
  for (int r = 0; r < 8; ++r) EXPECT_EQ(BinarySwapSchedule(plan, r, 1, 8).tile.Pixels(), 1u) << r;
}

TEST(SwapPlan, foldingPairsAreSiblingsAndAdjacentInTheOrder) {
  std::mt19937 rng(13);
  for (int n = 1; n <= 16; ++n)
    for (int trial = 0; trial < 4; ++trial) {
      const std::vector<int> tree = test::TreeOrder(n, rng);
      const std::vector<int> pos = positions(tree);
      const SwapPlan plan = SwapPlanFromTree(tree);
      int extras = 0;
      for (int r = 0; r < n; ++r) {
        const SwapPlan::Entry& e = plan.ranks[std::size_t(r)];
        if (e.foldTo < 0) continue;
        ++extras;
        EXPECT_EQ(e.foldTo, r - 1) << "n " << n << ": the tree's sibling pair (r-1, r)";
        EXPECT_EQ(std::abs(pos[std::size_t(r)] - pos[std::size_t(e.foldTo)]), 1) << "n " << n << " rank " << r;
        EXPECT_EQ(plan.ranks[std::size_t(e.foldTo)].foldFromInFront, pos[std::size_t(r)] > pos[std::size_t(e.foldTo)]);
      }
      EXPECT_EQ(extras, n - int(largestPowerOfTwo(unsigned(n))));

      const std::vector<int> shuffled = test::ShuffledOrder(n, rng);
      const std::vector<int> spos = positions(shuffled);
      const SwapPlan fromOrder = SwapPlanFromOrder(shuffled);
      for (int r = 0; r < n; ++r)
        if (const int into = fromOrder.ranks[std::size_t(r)].foldTo; into >= 0) {
          EXPECT_EQ(spos[std::size_t(r)], spos[std::size_t(into)] + 1) << "n " << n << " rank " << r;
        }
    }
}

TEST(SwapPlan, extraRanksFoldIntoTheirKdSiblings) {
  const std::vector<std::pair<int, std::vector<std::pair<int, int>>>> cases{
      {3, {{2, 1}}}, {5, {{4, 3}}}, {6, {{2, 1}, {5, 4}}}, {7, {{2, 1}, {4, 3}, {6, 5}}}};
  for (const auto& [n, folds] : cases) {
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    const SwapPlan plan = SwapPlanFromTree(order);
    std::vector<std::pair<int, int>> got;
    for (int r = 0; r < n; ++r)
      if (plan.ranks[std::size_t(r)].foldTo >= 0) got.emplace_back(r, plan.ranks[std::size_t(r)].foldTo);
    EXPECT_EQ(got, folds) << "n " << n;
  }
}

TEST(SwapPlan, treePlanFollowsTheKdDecomposition) {
  // SwapPlanFromTree assumes Decompose()'s tree: the left child of a node
  // takes ranks/2 of its ranks. Fold pairs and every round's partners must
  // be k-d siblings, or subtrees that are siblings.
  for (unsigned n = 1; n <= 16; ++n) {
    const KdTree tree = Decompose(glm::uvec3(64), glm::vec3(1.0f), n);
    for (const KdNode& node : tree.Nodes())
      if (!node.IsLeaf()) {
        const KdNode& left = tree.Nodes()[node.left];
        EXPECT_EQ(left.firstRank, node.firstRank) << "n " << n;
        EXPECT_EQ(left.ranks, node.ranks / 2) << "n " << n;
      }
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    const SwapPlan plan = SwapPlanFromTree(order);
    for (unsigned r = 0; r < n; ++r)
      if (const int into = plan.ranks[r].foldTo; into >= 0) {
        EXPECT_EQ(tree.Nodes()[tree.LeafOf(r)].parent, tree.Nodes()[tree.LeafOf(unsigned(into))].parent)
            << "n " << n << ": rank " << r << " folds into " << into;
      }
  }
}

TEST(SwapPlan, treePartnersAreKdSiblingsWhateverTheOrder) {
  std::mt19937 rng(14);
  std::vector<int> inOrder(8);
  std::iota(inOrder.begin(), inOrder.end(), 0);
  const SwapPlan reference = SwapPlanFromTree(inOrder);
  for (int r = 0; r < 8; ++r)
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(reference.ranks[std::size_t(r)].rounds[std::size_t(j)].partner, r ^ (1 << j));
      EXPECT_EQ(reference.ranks[std::size_t(r)].rounds[std::size_t(j)].partnerInFront, (r ^ (1 << j)) > r);
    }
  for (int trial = 0; trial < 8; ++trial) {
    const std::vector<int> order = test::TreeOrder(8, rng);
    const SwapPlan plan = SwapPlanFromTree(order);
    for (int r = 0; r < 8; ++r)
      for (int j = 0; j < 3; ++j) {
        const auto& x = plan.ranks[std::size_t(r)].rounds[std::size_t(j)];
        EXPECT_EQ(x.partner, reference.ranks[std::size_t(r)].rounds[std::size_t(j)].partner);
        EXPECT_EQ(x.keepLow, reference.ranks[std::size_t(r)].rounds[std::size_t(j)].keepLow);
      }
  }
}

TEST(SwapPlan, treePlanRejectsAnOrderThatIsNotATraversalOfTheTree) {
  const std::vector<int> order{0, 2, 1, 3};  // splits the sibling pair (0, 1)
  EXPECT_EQ(test::UsageErrorOf([&] { SwapPlanFromTree(order); }),
            "aura::ValidateSwapPlan(): round 0: rank 0 and rank 1 are not adjacent in the order on the sides they "
            "claim");
  // The order-based plan is right for it.
  EXPECT_EQ(test::UsageErrorOf([&] { ValidateSwapPlan(SwapPlanFromOrder(order), order); }), "no error");
}

TEST(SwapPlan, validationNamesTheFirstBrokenRule) {
  const std::vector<int> order{0, 1, 2};
  const SwapPlan good = SwapPlanFromTree(order);  // the k-d tree [0 | 1 2]: 2 folds into 1; 0 and 1 swap
  ASSERT_EQ(good.ranks[2].foldTo, 1);
  ASSERT_EQ(good.ranks[0].rounds.at(0).partner, 1);

  SwapPlan plan = good;
  plan.ranks[1].foldFromInFront = false;
  EXPECT_EQ(test::UsageErrorOf([&] { ValidateSwapPlan(plan, order); }),
            "aura::ValidateSwapPlan(): rank 1 has the fold from rank 2 on the wrong side");

  EXPECT_EQ(test::UsageErrorOf([&] { ValidateSwapPlan(good, std::vector<int>{2, 0, 1}); }),
            "aura::ValidateSwapPlan(): rank 2 folds into rank 1, which is not next to it in the order");

  plan = good;
  plan.ranks[1].rounds[0].keepLow = plan.ranks[0].rounds[0].keepLow;
  EXPECT_EQ(test::UsageErrorOf([&] { ValidateSwapPlan(plan, order); }),
            "aura::ValidateSwapPlan(): round 0: rank 0 and rank 1 keep the same half");

  plan = good;
  plan.ranks[1].rounds.clear();
  EXPECT_EQ(test::UsageErrorOf([&] { ValidateSwapPlan(plan, order); }),
            "aura::ValidateSwapPlan(): rank 1 has 0 rounds, rank 0 has 1");

  plan = good;
  plan.ranks[2].foldTo = -1;
  EXPECT_EQ(test::UsageErrorOf([&] { ValidateSwapPlan(plan, order); }),
            "aura::ValidateSwapPlan(): rank 1 expects a fold from rank 2, which does not send it");

  plan = good;
  plan.ranks[0].rounds[0].partner = 2;
  EXPECT_EQ(test::UsageErrorOf([&] { ValidateSwapPlan(plan, order); }),
            "aura::ValidateSwapPlan(): round 0: rank 0 swaps with rank 2");

  EXPECT_EQ(test::UsageErrorOf([&] { ValidateSwapPlan(good, std::vector<int>{0, 1}); }),
            "aura::ValidateSwapPlan(): the plan has 3 entries for 2 ranks");
}

}  // namespace
}  // namespace aura
