// The compositor: blending packed rows and encoded regions into an image
// region, on either side, and the default run blending.
#include "core/compositing/CpuCompositor.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "aura/Error.h"
#include "core/compositing/Sparse.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

TEST(Compositor, compositorBlendsOnlyInsideTheRegionOnTheRequestedSide) {
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& size : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{13u, 11u}}) {
      const auto [w, h] = size;
      const Image base = test::Patterned(format, w, h, 3);
      const Image other = test::Patterned(format, w, h, 200);
      const Region r{w / 3, h / 2, w - w / 3, h - h / 2};
      const auto incoming = PackRegion(other, r);
      const CpuCompositor compositor;
      Image front = base, behind = base;
      compositor.Over(front, r, incoming, Side::Front);
      compositor.Over(behind, r, incoming, Side::Behind);
      for (unsigned y = 0; y < h; ++y)
        for (unsigned x = 0; x < w; ++x) {
          const bool inside = x >= r.x && y >= r.y;
          if (!inside) {
            EXPECT_EQ(front.At(x, y), base.At(x, y));
            EXPECT_EQ(behind.At(x, y), base.At(x, y));
            continue;
          }
          const Color o = other.At(x, y), b = base.At(x, y);
          const Color expectFront = o + b * (1.0f - o.a), expectBehind = b + o * (1.0f - b.a);
          const float tolerance = format == Image::Format::RGBA8 ? 0.5f / 255.0f + 1e-6f : 1e-7f;
          for (int c = 0; c < 4; ++c) {
            EXPECT_NEAR(front.At(x, y)[c], expectFront[c], tolerance) << w << "x" << h << " " << x << "," << y;
            EXPECT_NEAR(behind.At(x, y)[c], expectBehind[c], tolerance) << w << "x" << h << " " << x << "," << y;
          }
        }
    }
}

TEST(Compositor, compositorRejectsIncomingOfTheWrongSize) {
  Image image(Image::Format::RGBA32F, 4, 4);
  try {
    CpuCompositor().Over(image, Region{0, 0, 2, 2}, std::vector<std::byte>(16), Side::Front);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::Compositor::Over(): 16 bytes for region 2x2+0+0, expected 64");
  }
}

// Straight `over` divides by the new alpha, so skipping a transparent pixel
// equals blending it up to float rounding: alpha stays exact, RGBA8 colours
// round back to the same value, float colours agree within 1e-6.
void expectSameComposite(const Image& viaEncoded, const Image& viaDense, AlphaMode mode, const std::string& what) {
  if (mode == AlphaMode::Premultiplied) {
    EXPECT_EQ(std::memcmp(viaEncoded.Data(), viaDense.Data(), viaDense.ByteSize()), 0) << what;
    return;
  }
  const float tolerance = viaDense.GetFormat() == Image::Format::RGBA8 ? 0.0f : 1e-6f;
  for (unsigned y = 0; y < viaDense.Height(); ++y)
    for (unsigned x = 0; x < viaDense.Width(); ++x) {
      const Color a = viaEncoded.At(x, y), b = viaDense.At(x, y);
      ASSERT_EQ(a.a, b.a) << what << " at " << x << "," << y;
      if (b.a == 0.0f) continue;  // no colour to speak of
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(a[k], b[k], tolerance) << what << " at " << x << "," << y;
    }
}

TEST(Compositor, compositingOnTheEncodedFormEqualsCompositingTheDenseRows) {
  std::mt19937 rng(33);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{13u, 11u}, std::pair{64u, 3u}})
      for (const test::Pattern pattern :
           {test::Pattern::Empty, test::Pattern::Full, test::Pattern::Checkerboard, test::Pattern::SinglePixel, test::Pattern::RandomSparse})
        for (const Region& r : test::SparseRegions(w, h))
          for (const Sparse sparse : {Sparse::Off, Sparse::Rect, Sparse::Rle})
            for (const AlphaMode mode : {AlphaMode::Premultiplied, AlphaMode::Straight})
              for (const Side side : {Side::Front, Side::Behind}) {
                const Image incoming = test::SparseImage(format, w, h, pattern, rng);
                const Image base = test::SparseImage(format, w, h, test::Pattern::RandomSparse, rng);
                const CpuCompositor compositor(mode);
                Image viaDense = base, viaEncoded = base;
                compositor.Over(viaDense, r, PackRegion(incoming, r), side);
                compositor.OverEncoded(viaEncoded, r, EncodeRegion(incoming, r, sparse), side);
                expectSameComposite(viaEncoded, viaDense, mode,
                                    std::to_string(w) + "x" + std::to_string(h) + " pattern " +
                                        std::to_string(int(pattern)) + " region " + r.ToString() + " sparse " +
                                        std::to_string(int(sparse)) + " mode " + std::to_string(int(mode)) + " side " +
                                        std::to_string(int(side)));
              }
}

// A compositor with the default doOverRuns, counting its calls.
class CountingCompositor final : public Compositor {
 public:
  mutable int calls = 0;

 private:
  void doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const override {
    ++calls;
    cpu_.Over(image, region, std::span(incoming, RegionBytes(region, image.GetFormat())), side);
  }
  CpuCompositor cpu_;
};

TEST(Compositor, aCompositorWithoutItsOwnRunBlendingGetsOneCallPerEncodedRegion) {
  std::mt19937 rng(34);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F}) {
    const Image incoming = test::SparseImage(format, 13, 11, test::Pattern::RandomSparse, rng);
    const Image base = test::SparseImage(format, 13, 11, test::Pattern::RandomSparse, rng);
    const Region r{2, 1, 9, 8};
    const auto bytes = EncodeRegion(incoming, r, Sparse::Rle);
    ASSERT_EQ(bytes[0], std::byte{2});
    const CountingCompositor counting;
    Image viaDefault = base, viaCpu = base;
    EXPECT_EQ(counting.OverEncoded(viaDefault, r, bytes, Side::Behind),
              CpuCompositor().OverEncoded(viaCpu, r, bytes, Side::Behind));
    EXPECT_EQ(counting.calls, 1);
    EXPECT_EQ(std::memcmp(viaDefault.Data(), viaCpu.Data(), viaCpu.ByteSize()), 0);
    // Nothing to blend: no call at all.
    Image untouched = base;
    counting.OverEncoded(untouched, r, EncodeRegion(Image(format, 13, 11), r, Sparse::Rle), Side::Front);
    EXPECT_EQ(counting.calls, 1);
  }
}

}  // namespace
}  // namespace aura
