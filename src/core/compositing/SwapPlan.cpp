#include "core/compositing/SwapPlan.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "aura/Error.h"
#include "core/compositing/Communicator.h"

namespace aura {
namespace {

[[noreturn]] void invalid(const std::string& why) { throw UsageError("aura::ValidateSwapPlan(): " + why); }

unsigned largestPowerOfTwo(unsigned n) {
  unsigned p = 1;
  while (p * 2 <= n) p *= 2;
  return p;
}

unsigned log2Of(unsigned p) {
  unsigned d = 0;
  while ((1u << d) < p) ++d;
  return d;
}

std::vector<int> positions(std::span<const int> order) {
  std::vector<int> pos(order.size());
  for (std::size_t q = 0; q < order.size(); ++q) pos[std::size_t(order[q])] = int(q);
  return pos;
}

// Rounds for survivors listed so that blocks of 2^j neighbours in the list
// are what round j has composited so far: the partner flips bit j.
void addRounds(SwapPlan& plan, const std::vector<int>& survivors, const std::vector<int>& pos) {
  const unsigned rounds = log2Of(unsigned(survivors.size()));
  for (std::size_t s = 0; s < survivors.size(); ++s) {
    auto& entry = plan.ranks[std::size_t(survivors[s])];
    for (unsigned j = 0; j < rounds; ++j) {
      const int partner = survivors[s ^ (std::size_t(1) << j)];
      entry.rounds.push_back(
          SwapPlan::Exchange{partner, pos[std::size_t(partner)] > pos[std::size_t(survivors[s])], ((s >> j) & 1) == 0});
    }
  }
}

void fold(SwapPlan& plan, int extra, int into, const std::vector<int>& pos) {
  plan.ranks[std::size_t(extra)].foldTo = into;
  plan.ranks[std::size_t(into)].foldFrom = extra;
  plan.ranks[std::size_t(into)].foldFromInFront = pos[std::size_t(extra)] > pos[std::size_t(into)];
}

// The balanced tree of SwapPlanFromTree: nodes at depth `target` hold one or
// two ranks; a pair folds its second rank into its first.
void collect(SwapPlan& plan, int lo, int hi, unsigned depth, unsigned target, const std::vector<int>& pos,
             std::vector<int>& survivors) {
  if (depth == target) {
    AURA_ASSERT(hi - lo == 1 || hi - lo == 2, "aura::SwapPlanFromTree(): unbalanced tree");
    if (hi - lo == 2) fold(plan, lo + 1, lo, pos);
    survivors.push_back(lo);
    return;
  }
  const int split = lo + (hi - lo) / 2;
  collect(plan, lo, split, depth + 1, target, pos, survivors);
  collect(plan, split, hi, depth + 1, target, pos, survivors);
}

}  // namespace

SwapPlan SwapPlanFromOrder(std::span<const int> order) {
  const auto n = unsigned(order.size());
  AURA_ASSERT(n >= 1, "aura::SwapPlanFromOrder(): empty order");
  const std::vector<int> pos = positions(order);
  SwapPlan plan;
  plan.ranks.resize(n);
  const unsigned extras = n - largestPowerOfTwo(n);
  std::vector<int> survivors;
  for (unsigned q = 0; q < n; ++q) {
    if (q < 2 * extras && q % 2 == 1) {
      fold(plan, order[q], order[q - 1], pos);
      continue;
    }
    survivors.push_back(order[q]);
  }
  addRounds(plan, survivors, pos);
  return plan;
}

SwapPlan SwapPlanFromTree(std::span<const int> order) {
  const auto n = unsigned(order.size());
  AURA_ASSERT(n >= 1, "aura::SwapPlanFromTree(): empty order");
  const std::vector<int> pos = positions(order);
  SwapPlan plan;
  plan.ranks.resize(n);
  std::vector<int> survivors;
  collect(plan, 0, int(n), 0, log2Of(largestPowerOfTwo(n)), pos, survivors);
  addRounds(plan, survivors, pos);
  ValidateSwapPlan(plan, order);
  return plan;
}

void ValidateSwapPlan(const SwapPlan& plan, std::span<const int> order) {
  const int n = int(order.size());
  if (n == 0) invalid("empty order");
  if (int(plan.ranks.size()) != n)
    invalid("the plan has " + std::to_string(plan.ranks.size()) + " entries for " + std::to_string(n) + " ranks");
  const std::vector<int> pos = positions(order);
  const auto valid = [n](int r) { return r >= 0 && r < n; };
  const auto at = [&](int r) -> const SwapPlan::Entry& { return plan.ranks[std::size_t(r)]; };

  // Each rank's composite covers the run [lo, hi] of positions so far.
  std::vector<int> lo(pos), hi(pos);
  std::vector<int> survivors;
  for (int r = 0; r < n; ++r) {
    const SwapPlan::Entry& e = at(r);
    if (e.foldTo >= 0) {
      if (!valid(e.foldTo) || e.foldTo == r) invalid(RankText(r) + " folds into " + RankText(e.foldTo));
      if (at(e.foldTo).foldFrom != r)
        invalid(RankText(r) + " folds into " + RankText(e.foldTo) + ", which does not expect it");
      if (at(e.foldTo).foldTo >= 0)
        invalid(RankText(r) + " folds into " + RankText(e.foldTo) + ", which folds itself");
      if (e.foldFrom >= 0 || !e.rounds.empty())
        invalid(RankText(r) + " folds into " + RankText(e.foldTo) + " but also receives or swaps");
      continue;
    }
    if (e.foldFrom >= 0) {
      if (!valid(e.foldFrom) || at(e.foldFrom).foldTo != r)
        invalid(RankText(r) + " expects a fold from " + RankText(e.foldFrom) + ", which does not send it");
      const int a = pos[std::size_t(r)], b = pos[std::size_t(e.foldFrom)];
      if (std::abs(a - b) != 1)
        invalid(RankText(e.foldFrom) + " folds into " + RankText(r) + ", which is not next to it in the order");
      if (e.foldFromInFront != (b > a))
        invalid(RankText(r) + " has the fold from " + RankText(e.foldFrom) + " on the wrong side");
      lo[std::size_t(r)] = std::min(a, b);
      hi[std::size_t(r)] = std::max(a, b);
    }
    survivors.push_back(r);
  }

  const std::size_t rounds = at(survivors.front()).rounds.size();
  if (rounds >= 31 || survivors.size() != (std::size_t(1) << rounds))
    invalid(std::to_string(survivors.size()) + " ranks swap, in " + std::to_string(rounds) +
            " rounds (needs a power of two: 2^rounds)");
  for (const int r : survivors)
    if (at(r).rounds.size() != rounds)
      invalid(RankText(r) + " has " + std::to_string(at(r).rounds.size()) + " rounds, " + RankText(survivors.front()) +
              " has " + std::to_string(rounds));

  // The keepLow choices so far name the region a rank holds.
  std::vector<std::uint32_t> history(std::size_t(n), 0);
  for (std::size_t j = 0; j < rounds; ++j) {
    const std::string where = "round " + std::to_string(j) + ": ";
    std::vector<int> newLo(lo), newHi(hi);
    for (const int r : survivors) {
      const SwapPlan::Exchange& x = at(r).rounds[j];
      const int p = x.partner;
      if (!valid(p) || p == r || at(p).foldTo >= 0) invalid(where + RankText(r) + " swaps with " + RankText(p));
      const SwapPlan::Exchange& y = at(p).rounds[j];
      if (y.partner != r) invalid(where + RankText(r) + " swaps with " + RankText(p) + ", which swaps with " + RankText(y.partner));
      if (x.keepLow == y.keepLow) invalid(where + RankText(r) + " and " + RankText(p) + " keep the same half");
      if (history[std::size_t(r)] != history[std::size_t(p)])
        invalid(where + RankText(r) + " and " + RankText(p) + " hold different regions");
      const bool adjacent = x.partnerInFront ? lo[std::size_t(p)] == hi[std::size_t(r)] + 1
                                             : hi[std::size_t(p)] == lo[std::size_t(r)] - 1;
      if (!adjacent || x.partnerInFront == y.partnerInFront)
        invalid(where + RankText(r) + " and " + RankText(p) + " are not adjacent in the order on the sides they claim");
      newLo[std::size_t(r)] = std::min(lo[std::size_t(r)], lo[std::size_t(p)]);
      newHi[std::size_t(r)] = std::max(hi[std::size_t(r)], hi[std::size_t(p)]);
    }
    for (const int r : survivors) history[std::size_t(r)] |= std::uint32_t(at(r).rounds[j].keepLow) << j;
    lo = std::move(newLo);
    hi = std::move(newHi);
  }
  // Mutual, region-preserving rounds leave every survivor a distinct region;
  // adjacency leaves each composite a run, so it covers the whole order.
  for (const int r : survivors)
    if (lo[std::size_t(r)] != 0 || hi[std::size_t(r)] != n - 1)
      invalid(RankText(r) + " ends with positions " + std::to_string(lo[std::size_t(r)]) + ".." +
              std::to_string(hi[std::size_t(r)]) + " of 0.." + std::to_string(n - 1));
}

SwapSchedule BinarySwapSchedule(const SwapPlan& plan, int r, unsigned width, unsigned height) {
  AURA_ASSERT(r >= 0 && std::size_t(r) < plan.ranks.size(),
              "aura::BinarySwapSchedule(): " + RankText(r) + " is not in the plan");
  const SwapPlan::Entry& entry = plan.ranks[std::size_t(r)];
  SwapSchedule schedule;
  if (entry.foldTo >= 0) {
    schedule.extra = true;
    return schedule;
  }
  Region current{0, 0, width, height};
  for (std::size_t j = 0; j < entry.rounds.size(); ++j) {
    bool splitX = j % 2 == 0;
    if (splitX && current.w < 2 && current.h >= 2) splitX = false;
    if (!splitX && current.h < 2 && current.w >= 2) splitX = true;
    Region low = current, high = current;
    if (splitX) {
      low.w = current.w / 2;
      high.x = current.x + low.w;
      high.w = current.w - low.w;
    } else {
      low.h = current.h / 2;
      high.y = current.y + low.h;
      high.h = current.h - low.h;
    }
    const bool keepLow = entry.rounds[j].keepLow;
    schedule.rounds.push_back(SwapRound{keepLow ? low : high, keepLow ? high : low});
    current = schedule.rounds.back().keep;
  }
  schedule.tile = current;
  return schedule;
}

}  // namespace aura
