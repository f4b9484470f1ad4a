// Helpers shared by the compositing and display-server tests: visibility
// orders, solid RGBA8 images, and the text of a UsageError.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "aura/Error.h"
#include "aura/Image.h"

namespace aura::test {

// A random back-to-front traversal of the balanced tree over ranks [lo, hi)
// (the tree of SwapPlanFromTree), as a k-d tree's visibility order is.
inline void TreeOrder(int lo, int hi, std::mt19937& rng, std::vector<int>& out) {
  if (hi - lo == 1) {
    out.push_back(lo);
    return;
  }
  const int split = lo + (hi - lo) / 2;
  const bool leftFirst = rng() % 2;
  TreeOrder(leftFirst ? lo : split, leftFirst ? split : hi, rng, out);
  TreeOrder(leftFirst ? split : lo, leftFirst ? hi : split, rng, out);
}

inline std::vector<int> TreeOrder(int n, std::mt19937& rng) {
  std::vector<int> order;
  TreeOrder(0, n, rng, order);
  return order;
}

inline std::vector<int> ShuffledOrder(int n, std::mt19937& rng) {
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

using Rgba = std::array<std::uint8_t, 4>;

inline Image Solid(unsigned w, unsigned h, Rgba c) {
  Image image(Image::Format::RGBA8, w, h);
  for (std::size_t i = 0; i < image.ByteSize(); i += 4) std::memcpy(image.Data() + i, c.data(), 4);
  return image;
}

inline Rgba PixelAt(const Image& image, unsigned x, unsigned y) {
  Rgba c;
  std::memcpy(c.data(), image.Data() + (std::size_t(y) * image.Width() + x) * 4, 4);
  return c;
}

// The text of the UsageError f throws, or "no error".
template <class F>
std::string UsageErrorOf(F&& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace aura::test
