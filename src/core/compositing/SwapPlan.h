// Binary swap's schedule: who pairs with whom in which round (SwapPlan),
// derived from the k-d tree or from the visibility order and checked, and
// the regions each rank keeps and sends (BinarySwapSchedule).
// docs/compositing/binaryswap.md.
#pragma once

#include <span>
#include <vector>

#include "core/compositing/Region.h"

namespace aura {

// Who binary swap pairs with, for one frame: the k-d tree's pairing (see
// SwapPlanFromTree) or one derived from the visibility order alone
// (SwapPlanFromOrder). ValidateSwapPlan says what a plan must satisfy.
struct SwapPlan {
  struct Exchange {
    int partner = -1;
    bool partnerInFront = false;  // the partner's composite is nearer the eye in this frame
    bool keepLow = true;          // keep the low half (left of an x split, bottom of a y split)
  };
  struct Entry {
    int foldTo = -1;                // >= 0: an extra rank: sends its whole image there, then has no tile
    int foldFrom = -1;              // >= 0: composites that extra rank's whole image before the rounds
    bool foldFromInFront = false;
    std::vector<Exchange> rounds;   // bottom-up, one per round; empty for an extra rank
  };
  std::vector<Entry> ranks;  // indexed by rank
};

// For the k-d tree of Decompose() (sortlast/Decomposition.h): the binary
// tree over ranks 0..n-1 in index order (rank r is leaf r) whose node
// holding ranks [lo, hi) has the children [lo, s) and [s, hi),
// s = lo + (hi - lo) / 2 (the left side takes ranks/2). With p the largest
// power of two <= n, its leaves lie at depth log2(p) or one deeper, and the
// deeper ones are sibling pairs (r, r+1): r+1 folds into r. The p remaining
// ranks swap bottom-up with the partners the tree gives, the same every
// frame; only partnerInFront follows `order`. UsageError (from
// ValidateSwapPlan) if `order` is not a back-to-front traversal of the tree
// (the bsp order is; the centroid order may not be: use SwapPlanFromOrder).
SwapPlan SwapPlanFromTree(std::span<const int> order);
// From the order alone, right for any order (e.g. sorted by centroid):
// positions 2i+1 fold into 2i for the first n - p pairs, then the survivors
// swap with neighbours in the order. Partners change with the viewpoint.
SwapPlan SwapPlanFromOrder(std::span<const int> order);
// Checks that a plan composites every pixel of every rank exactly once and
// in order: extra ranks fold into a survivor adjacent in the order; all
// survivors (a power of two) have the same number of rounds; partners are
// mutual, hold the same region and adjacent ranges of the order, disagree on
// keepLow and partnerInFront and say truly who is in front. UsageError
// naming the first violation.
void ValidateSwapPlan(const SwapPlan& plan, std::span<const int> order);

// The regions of one rank's rounds, as the strategy runs them. Round j
// splits the current region on x if j is even, on y if odd (the other axis
// if that side is under 2 pixels); the low half is the first floor(size/2).
struct SwapRound {
  Region keep;
  Region send;
};
struct SwapSchedule {
  std::vector<SwapRound> rounds;
  Region tile;        // the final region (empty for an extra rank)
  bool extra = false;  // folds into another rank and has no tile
};
SwapSchedule BinarySwapSchedule(const SwapPlan& plan, int rank, unsigned width, unsigned height);

}  // namespace aura
