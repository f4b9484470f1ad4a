// Helpers shared by the compositing and display-server tests: visibility
// orders, solid, patterned and sparse images, and the text of a UsageError.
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
#include "core/compositing/Tile.h"
#include "core/compositing/Region.h"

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

// A tile of one colour over `region` (Tile::kFinalLayer: finished pixels).
inline Tile SolidTile(Region region, Rgba c, int layer = Tile::kFinalLayer) {
  return Tile{region, Solid(region.w, region.h, c), layer};
}

// The same with one window depth d at every pixel (stencil mode).
inline Tile DepthTile(Region region, Rgba c, float d) {
  Tile t = SolidTile(region, c);
  t.depth.assign(region.Pixels(), d);
  return t;
}

inline Rgba PixelAt(const Image& image, unsigned x, unsigned y) {
  Rgba c;
  std::memcpy(c.data(), image.Data() + (std::size_t(y) * image.Width() + x) * 4, 4);
  return c;
}

// Premultiplied pixels whose alpha runs through every value in a pattern
// that `seed` shifts.
inline Image Patterned(Image::Format format, unsigned w, unsigned h, unsigned seed) {
  Image image(format, w, h);
  for (unsigned y = 0; y < h; ++y)
    for (unsigned x = 0; x < w; ++x) {
      const float a = float((x * 7 + y * 13 + seed) % 256) / 255.0f;
      image.Set(x, y, Color(a * float(x % 5) / 4.0f, a * float(y % 3) / 2.0f, a * 0.5f, a));
    }
  return image;
}

enum class Pattern { Empty, Full, Checkerboard, SinglePixel, RandomSparse };

// Valid premultiplied pixels in `pattern`, alpha 0 elsewhere (transparent
// black); an active pixel's alpha is at least one RGBA8 step.
inline Image SparseImage(Image::Format format, unsigned w, unsigned h, Pattern pattern, std::mt19937& rng) {
  Image image(format, w, h);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (unsigned y = 0; y < h; ++y)
    for (unsigned x = 0; x < w; ++x) {
      const bool active = pattern == Pattern::Full || (pattern == Pattern::Checkerboard && (x + y) % 2 == 0) ||
                          (pattern == Pattern::SinglePixel && x == w / 2 && y == h / 3) ||
                          (pattern == Pattern::RandomSparse && rng() % 10 < 3);
      if (!active) continue;
      const float a = (1.0f + 254.0f * u(rng)) / 255.0f;
      image.Set(x, y, Color(a * u(rng), a * u(rng), a * u(rng), a));
    }
  return image;
}

// What the format spec needs to know of a region, counted pixel by pixel:
// active pixels, maximal runs of them in packed row order, their bounds.
struct Census {
  std::size_t active = 0, runs = 0;
  Region bounds;
};

inline Census CensusOf(const Image& image, const Region& r) {
  Census c;
  unsigned x0 = ~0u, y0 = ~0u, x1 = 0, y1 = 0;
  bool previous = false;
  for (unsigned y = r.y; y < r.y + r.h; ++y)
    for (unsigned x = r.x; x < r.x + r.w; ++x) {
      const bool active = image.At(x, y).a != 0.0f;
      if (active) {
        ++c.active;
        c.runs += !previous;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
      previous = active;
    }
  if (c.active) c.bounds = Region{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
  return c;
}

// The regions the sparse tests cover in a w x h image: the whole image, an
// inner one, a row and an empty one.
inline std::vector<Region> SparseRegions(unsigned w, unsigned h) {
  return {FullRegion(Image(Image::Format::RGBA8, w, h)), Region{w / 3, h / 4, w - w / 3 - (w > 2), h - h / 4},
          Region{0, h / 2, w, 1}, Region{w / 2, 0, 0, h}};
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
