#pragma once
// The visibility order that `aura-launch --dump` writes beside the brick
// images, shared by the compositing benchmarks (NetCompositing, IceT).

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "aura/Error.h"

namespace aura::bench {

// The order file lists ranks back to front, one per line.
inline std::vector<int> ReadRankOrder(const std::string& path, int n) {
  std::ifstream in(path);
  if (!in) throw aura::FileError(path + ": cannot open");
  std::vector<int> order;
  for (int r; in >> r;) order.push_back(r);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i)
    if (int(sorted.size()) != n || sorted[std::size_t(i)] != i)
      throw aura::FileError(path + ": expected a permutation of the ranks 0.." + std::to_string(n - 1));
  return order;
}

}  // namespace aura::bench
