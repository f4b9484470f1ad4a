// Regions of an image: packing, strips, the image's bounds and the
// bounding rectangle of its active pixels.
#include "core/compositing/Region.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include "aura/Error.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

constexpr std::size_t kSpareForTest = 8;

TEST(Region, regionsPackAndUnpackToTheSamePixels) {
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const Region r : {Region{0, 0, 7, 5}, Region{2, 1, 3, 3}, Region{0, 2, 7, 2}, Region{6, 4, 1, 1},
                           Region{3, 0, 0, 5}}) {
      const Image src = test::Patterned(format, 7, 5, 1);
      const auto bytes = PackRegion(src, r, kSpareForTest);
      EXPECT_EQ(bytes.size(), RegionBytes(r, format));
      EXPECT_GE(bytes.capacity(), bytes.size() + kSpareForTest);
      Image dst(format, 7, 5);
      UnpackRegion(bytes, r, dst);
      const Image copy = CopyRegion(src, r);
      ASSERT_EQ(copy.Width(), r.w);
      ASSERT_EQ(copy.Height(), r.h);
      for (unsigned y = 0; y < 5; ++y)
        for (unsigned x = 0; x < 7; ++x) {
          const bool inside = x >= r.x && x < r.x + r.w && y >= r.y && y < r.y + r.h;
          EXPECT_EQ(dst.At(x, y), inside ? src.At(x, y) : Color(0.0f)) << r.ToString() << " at " << x << "," << y;
          if (inside) {
            EXPECT_EQ(copy.At(x - r.x, y - r.y), src.At(x, y));
          }
        }
      Image pasted(format, 7, 5);
      PasteRegion(copy, r, pasted);
      EXPECT_EQ(std::memcmp(pasted.Data(), dst.Data(), dst.ByteSize()), 0) << r.ToString();
    }
}

TEST(Region, emptyRegionsMoveNoBytesFromOrToANullPointer) {
  // An empty region's bytes and copy have no storage (null data); the
  // sanitizer build (UBSan: memcpy's arguments are nonnull) checks that
  // nothing is copied from or to them.
  for (const Region r : {Region{3, 0, 0, 5}, Region{0, 4, 7, 0}}) {
    const Image src = test::Patterned(Image::Format::RGBA8, 7, 5, 1);
    Image dst = src;
    UnpackRegion(std::span<const std::byte>(), r, dst);
    const Image copy = CopyRegion(src, r);
    EXPECT_EQ(copy.Width(), r.w);
    EXPECT_EQ(copy.Height(), r.h);
    PasteRegion(copy, r, dst);
    EXPECT_EQ(std::memcmp(dst.Data(), src.Data(), src.ByteSize()), 0) << r.ToString();
  }
}

TEST(Region, regionsOutsideTheImageAreRejected) {
  Image image(Image::Format::RGBA8, 7, 5);
  try {
    PackRegion(image, Region{5, 0, 3, 1});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::PackRegion(): region 3x1+5+0 is outside the 7x5 image");
  }
  // A width that wraps around 32 bits is outside too.
  EXPECT_FALSE(Contains(FullRegion(image), Region{2, 0, 0xFFFFFFFFu, 1}));
  try {
    UnpackRegion(std::vector<std::byte>(3), Region{0, 0, 1, 1}, image);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::UnpackRegion(): 3 bytes for region 1x1+0+0, expected 4");
  }
}

TEST(Region, stripsPartitionTheRows) {
  for (unsigned n = 1; n <= 9; ++n)
    for (unsigned h : {1u, 5u, 48u}) {
      unsigned next = 0;
      for (unsigned k = 0; k < n; ++k) {
        const Region s = StripRegion(k, n, 7, h);
        EXPECT_EQ(s.x, 0u);
        EXPECT_EQ(s.w, 7u);
        EXPECT_EQ(s.y, next);
        EXPECT_LE(s.h, h / n + 1);
        next = s.y + s.h;
      }
      EXPECT_EQ(next, h) << n << " strips of " << h;
    }
}

TEST(Region, activeBoundsAreTheBoundingRectangleOfTheActivePixels) {
  std::mt19937 rng(30);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{13u, 11u}, std::pair{64u, 3u}})
      for (const test::Pattern pattern :
           {test::Pattern::Empty, test::Pattern::Full, test::Pattern::Checkerboard, test::Pattern::SinglePixel, test::Pattern::RandomSparse})
        for (const Region& r : test::SparseRegions(w, h)) {
          const Image image = test::SparseImage(format, w, h, pattern, rng);
          const test::Census c = test::CensusOf(image, r);
          const Region b = ActiveBounds(image, r);
          if (c.active == 0) {
            EXPECT_EQ(b, (Region{r.x, r.y, 0, 0})) << r.ToString();
          } else {
            EXPECT_EQ(b, c.bounds) << w << "x" << h << " pattern " << int(pattern) << " region " << r.ToString();
          }
        }
  // A ring: the rows between the first and the last only widen the bounds.
  Image ring(Image::Format::RGBA8, 9, 6);
  for (const auto& [x, y] : {std::pair{4u, 1u}, std::pair{1u, 2u}, std::pair{7u, 3u}, std::pair{5u, 4u}})
    ring.Set(x, y, Color(0.5f));
  EXPECT_EQ(ActiveBounds(ring, FullRegion(ring)), (Region{1, 1, 7, 4}));
}

}  // namespace
}  // namespace aura
