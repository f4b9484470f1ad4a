// The compositor: blending packed rows and encoded regions into an image
// region, on either side, and the default run blending.
#include "core/compositing/CpuCompositor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "aura/Error.h"
#include "core/compositing/AlphaConversion.h"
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

TEST(Compositor, straightAlphaConversionIsUndoneExactlyInRgba8AndCloselyInFloat) {
  // Every valid premultiplied RGBA8 pixel (colour <= alpha) survives the round trip.
  Image bytes(Image::Format::RGBA8, 256, 256);
  auto* p = reinterpret_cast<std::uint8_t*>(bytes.Data());
  for (unsigned a = 0; a < 256; ++a)
    for (unsigned c = 0; c < 256; ++c) {
      std::uint8_t* q = p + (std::size_t(a) * 256 + c) * 4;
      q[0] = q[1] = q[2] = std::uint8_t(std::min(c, a));
      q[3] = std::uint8_t(a);
    }
  Image straight = bytes;
  ToStraightAlpha(straight);
  // Half alpha, quarter colour: straight 128 (127.5 rounded up).
  EXPECT_EQ(reinterpret_cast<const std::uint8_t*>(straight.Data())[(128 * 256 + 64) * 4], 128);
  ToPremultipliedAlpha(straight);
  EXPECT_EQ(std::memcmp(straight.Data(), bytes.Data(), bytes.ByteSize()), 0);

  Image floats(Image::Format::RGBA32F, 3, 1);
  floats.Set(0, 0, Color(0.1f, 0.2f, 0.3f, 0.4f));
  floats.Set(1, 0, Color(1e-6f, 0.0f, 2e-6f, 4e-6f));
  floats.Set(2, 0, Color(0.0f));
  Image wide = floats;
  ToStraightAlpha(wide);
  EXPECT_NEAR(wide.At(0, 0).g, 0.5f, 1e-6f);
  EXPECT_NEAR(wide.At(1, 0).b, 0.5f, 1e-6f);
  EXPECT_EQ(wide.At(2, 0), Color(0.0f));
  ToPremultipliedAlpha(wide);
  for (unsigned x = 0; x < 3; ++x)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(wide.At(x, 0)[c], floats.At(x, 0)[c], 1e-7f) << x << " " << c;
}

}  // namespace
}  // namespace aura
