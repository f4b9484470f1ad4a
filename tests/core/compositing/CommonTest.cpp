// The shared pixel code: regions, packing, tiles and the display's assembly,
// the compositor and the sparse codecs.
#include "core/compositing/Common.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "aura/Error.h"

namespace aura {
namespace {

constexpr std::size_t kSpareForTest = 8;

Image patterned(Image::Format format, unsigned w, unsigned h, unsigned seed) {
  Image image(format, w, h);
  for (unsigned y = 0; y < h; ++y)
    for (unsigned x = 0; x < w; ++x) {
      const float a = float((x * 7 + y * 13 + seed) % 256) / 255.0f;
      image.Set(x, y, Color(a * float(x % 5) / 4.0f, a * float(y % 3) / 2.0f, a * 0.5f, a));
    }
  return image;
}

TEST(CompositingCommon, regionsPackAndUnpackToTheSamePixels) {
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const Region r : {Region{0, 0, 7, 5}, Region{2, 1, 3, 3}, Region{0, 2, 7, 2}, Region{6, 4, 1, 1},
                           Region{3, 0, 0, 5}}) {
      const Image src = patterned(format, 7, 5, 1);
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

TEST(CompositingCommon, regionsOutsideTheImageAreRejected) {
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

TEST(CompositingCommon, stripsPartitionTheRows) {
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

TEST(CompositingCommon, compositorBlendsOnlyInsideTheRegionOnTheRequestedSide) {
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& size : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{13u, 11u}}) {
      const auto [w, h] = size;
      const Image base = patterned(format, w, h, 3);
      const Image other = patterned(format, w, h, 200);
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

TEST(CompositingCommon, compositorRejectsIncomingOfTheWrongSize) {
  Image image(Image::Format::RGBA32F, 4, 4);
  try {
    CpuCompositor().Over(image, Region{0, 0, 2, 2}, std::vector<std::byte>(16), Side::Front);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::Compositor::Over(): 16 bytes for region 2x2+0+0, expected 64");
  }
}

TEST(CompositingCommon, assemblerPastesFinishedTilesAndCompositesLayersBackToFront) {
  const auto f = Image::Format::RGBA32F;
  std::vector<Tile> tiles;
  Image farther(f, 2, 1), nearer(f, 2, 1), finished(f, 1, 1);
  farther.Set(0, 0, Color(0.0f, 0.0f, 1.0f, 1.0f));
  farther.Set(1, 0, Color(0.0f, 0.0f, 1.0f, 1.0f));
  nearer.Set(0, 0, Color(0.5f, 0.0f, 0.0f, 0.5f));
  finished.Set(0, 0, Color(0.25f, 0.25f, 0.25f, 0.25f));
  tiles.push_back(Tile{Region{0, 1, 2, 1}, nearer, 1});  // sent first, composited last
  tiles.push_back(Tile{Region{0, 1, 2, 1}, farther, 0});
  tiles.push_back(Tile{Region{1, 0, 1, 1}, finished, Tile::kFinalLayer});
  const Image out = AssembleFinalImage(2, 2, f, tiles, CpuCompositor());
  EXPECT_EQ(out.At(0, 0), Color(0.0f));
  EXPECT_EQ(out.At(1, 0), Color(0.25f));
  EXPECT_EQ(out.At(0, 1), Color(0.5f, 0.0f, 0.5f, 1.0f));
  EXPECT_EQ(out.At(1, 1), Color(0.0f, 0.0f, 1.0f, 1.0f));
}

std::string assembleError(const Tile& tile) {
  try {
    AssembleFinalImage(4, 4, Image::Format::RGBA8, std::span(&tile, 1), CpuCompositor());
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CompositingCommon, assemblerRejectsTilesThatDoNotFit) {
  EXPECT_EQ(assembleError(Tile{Region{0, 0, 1, 1}, Image(Image::Format::RGBA32F, 1, 1)}),
            "tile 0: format RGBA32F, the frame is RGBA8");
  EXPECT_EQ(assembleError(Tile{Region{0, 0, 2, 1}, Image(Image::Format::RGBA8, 1, 1)}),
            "tile 0: 1x1 pixels for region 2x1+0+0");
  EXPECT_EQ(assembleError(Tile{Region{3, 3, 2, 1}, Image(Image::Format::RGBA8, 2, 1)}),
            "tile 0: region 2x1+3+3 is outside the 4x4 image");
  EXPECT_EQ(assembleError(Tile{Region{0, 0, 1, 1}, Image(Image::Format::RGBA8, 1, 1), -2}),
            "tile 0: layer -2 (expected -1 or a position >= 0)");
}

TEST(CompositingCommon, tilesRoundTripThroughBytes) {
  const Tile tile{Region{3, 2, 7, 5}, patterned(Image::Format::RGBA32F, 7, 5, 9), 4};
  ByteWriter w;
  WriteTile(w, tile);
  EXPECT_EQ(w.Size(), 21u + 7 * 5 * 16);
  const auto bytes = w.Take();
  ByteReader r(bytes, "tile");
  const Tile back = ReadTile(r);
  r.ExpectEnd();
  EXPECT_EQ(back.region, tile.region);
  EXPECT_EQ(back.layer, 4);
  ASSERT_EQ(back.pixels.GetFormat(), Image::Format::RGBA32F);
  EXPECT_EQ(std::memcmp(back.pixels.Data(), tile.pixels.Data(), tile.pixels.ByteSize()), 0);
}

TEST(CompositingCommon, tileReadingRejectsSizesBeyondTheBytes) {
  ByteWriter w;
  w.Put(std::int32_t(-1));
  for (std::uint32_t v : {0u, 0u, 100000u, 100000u}) w.Put(v);
  w.Put(std::uint8_t(0));
  w.PutBytes(std::vector<std::byte>(12));
  const auto bytes = w.Take();
  ByteReader r(bytes, "tile");
  try {
    ReadTile(r);
    FAIL() << "no error";
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(), "tile: pixels: 100000x100000 RGBA8 pixels need more than the 12 bytes left");
  }
  ByteWriter bad;
  bad.Put(std::int32_t(0));
  for (std::uint32_t v : {0u, 0u, 1u, 1u}) bad.Put(v);
  bad.Put(std::uint8_t(7));
  const auto badBytes = bad.Take();
  ByteReader r2(badBytes, "tile");
  try {
    ReadTile(r2);
    FAIL() << "no error";
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(), "tile: format: unknown value 7");
  }
}

// --- sparse images -------------------------------------------------------------

enum class Pattern { Empty, Full, Checkerboard, SinglePixel, RandomSparse };

// Valid premultiplied pixels in `pattern`, alpha 0 elsewhere (transparent
// black); an active pixel's alpha is at least one RGBA8 step.
Image sparseImage(Image::Format format, unsigned w, unsigned h, Pattern pattern, std::mt19937& rng) {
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

Census census(const Image& image, const Region& r) {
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

// The encoding the format (Common.h) prescribes: the header, then the
// sparse body unless the dense rows are smaller.
struct Expected {
  std::size_t bytes;
  std::uint8_t mode;
};

Expected expectedEncoding(Sparse sparse, const Census& c, const Region& r, std::size_t bpp) {
  const std::size_t dense = 4 + r.Pixels() * bpp;
  const std::size_t rect = 4 + 16 + c.bounds.Pixels() * bpp, rle = 4 + 8 * c.runs + c.active * bpp;
  if (sparse == Sparse::Rect && rect <= dense) return {rect, 1};
  if (sparse == Sparse::Rle && rle <= dense) return {rle, 2};
  return {dense, 0};
}

std::vector<Region> sparseRegions(unsigned w, unsigned h) {
  return {FullRegion(Image(Image::Format::RGBA8, w, h)), Region{w / 3, h / 4, w - w / 3 - (w > 2), h - h / 4},
          Region{0, h / 2, w, 1}, Region{w / 2, 0, 0, h}};
}

TEST(CompositingCommon, activeBoundsAreTheBoundingRectangleOfTheActivePixels) {
  std::mt19937 rng(30);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{13u, 11u}, std::pair{64u, 3u}})
      for (const Pattern pattern :
           {Pattern::Empty, Pattern::Full, Pattern::Checkerboard, Pattern::SinglePixel, Pattern::RandomSparse})
        for (const Region& r : sparseRegions(w, h)) {
          const Image image = sparseImage(format, w, h, pattern, rng);
          const Census c = census(image, r);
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

TEST(CompositingCommon, sparseEncodingsRoundTripAndHaveTheSizeTheFormatGives) {
  std::mt19937 rng(31);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{13u, 11u}, std::pair{64u, 3u}})
      for (const Pattern pattern :
           {Pattern::Empty, Pattern::Full, Pattern::Checkerboard, Pattern::SinglePixel, Pattern::RandomSparse})
        for (const Region& r : sparseRegions(w, h))
          for (const Sparse sparse : {Sparse::Off, Sparse::Rect, Sparse::Rle}) {
            const Image src = sparseImage(format, w, h, pattern, rng);
            const std::size_t bpp = src.BytesPerPixel();
            const Census c = census(src, r);
            const std::string what = std::to_string(w) + "x" + std::to_string(h) + " pattern " +
                                     std::to_string(int(pattern)) + " region " + r.ToString() + " sparse " +
                                     std::to_string(int(sparse)) + " bpp " + std::to_string(bpp);
            const auto bytes = EncodeRegion(src, r, sparse, kSpareForTest);
            const Expected expected = expectedEncoding(sparse, c, r, bpp);
            ASSERT_EQ(bytes.size(), expected.bytes) << what;
            EXPECT_GE(bytes.capacity(), bytes.size() + kSpareForTest) << what;
            const auto mode = std::uint8_t(bytes[0]);
            EXPECT_EQ(mode, expected.mode) << what;

            // Into transparent black: exactly the region's pixels.
            Image reference(format, w, h), pasted(format, w, h);
            UnpackRegion(PackRegion(src, r), r, reference);
            const Region carried = PasteEncoded(bytes, r, pasted);
            EXPECT_EQ(std::memcmp(pasted.Data(), reference.Data(), reference.ByteSize()), 0) << what;
            EXPECT_TRUE(Contains(r, carried) && (c.active == 0 || Contains(carried, c.bounds)))
                << what << ": " << carried.ToString();
            if (mode == 0) {
              EXPECT_EQ(carried, r) << what;
            }
            if (mode == 1) {
              EXPECT_EQ(carried, c.active ? c.bounds : (Region{r.x, r.y, 0, 0})) << what;
            }

            // Into other pixels: the active ones replace them, rle leaves the rest.
            Image marked = sparseImage(format, w, h, Pattern::Full, rng);
            const Image before = marked;
            PasteEncoded(bytes, r, marked);
            for (unsigned y = 0; y < h; ++y)
              for (unsigned x = 0; x < w; ++x) {
                const bool inside = Contains(r, Region{x, y, 1, 1});
                const bool active = inside && src.At(x, y).a != 0.0f;
                const bool kept = !Contains(carried, Region{x, y, 1, 1}) || (mode == 2 && !active);
                EXPECT_EQ(marked.At(x, y), active ? src.At(x, y)
                                           : kept ? before.At(x, y)
                                                  : Color(0.0f))
                    << what << " at " << x << "," << y;
              }
          }
}

TEST(CompositingCommon, rleFallsBackToDenseWhereRunsCostMoreThanTheyLeaveOut) {
  std::mt19937 rng(32);
  // 8x8 checkerboard, 32 active pixels in 29 runs (runs follow the packed
  // order, so three join across a row end). RGBA8: 4 + 29*8 + 32*4 = 364
  // bytes against 4 + 64*4 = 260 dense; RGBA32F: 4 + 29*8 + 32*16 = 748
  // against 1028.
  const Image board8 = sparseImage(Image::Format::RGBA8, 8, 8, Pattern::Checkerboard, rng);
  const auto bytes8 = EncodeRegion(board8, FullRegion(board8), Sparse::Rle);
  EXPECT_EQ(bytes8.size(), 260u);
  EXPECT_EQ(bytes8[0], std::byte{0});
  const Image boardF = sparseImage(Image::Format::RGBA32F, 8, 8, Pattern::Checkerboard, rng);
  const auto bytesF = EncodeRegion(boardF, FullRegion(boardF), Sparse::Rle);
  EXPECT_EQ(bytesF.size(), 748u);
  EXPECT_EQ(bytesF[0], std::byte{2});
  // A transparent image: the header alone (rle), the header and an empty rectangle (rect).
  const Image none(Image::Format::RGBA32F, 5, 3);
  EXPECT_EQ(EncodeRegion(none, FullRegion(none), Sparse::Rle).size(), 4u);
  EXPECT_EQ(EncodeRegion(none, FullRegion(none), Sparse::Rect).size(), 20u);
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

TEST(CompositingCommon, compositingOnTheEncodedFormEqualsCompositingTheDenseRows) {
  std::mt19937 rng(33);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{13u, 11u}, std::pair{64u, 3u}})
      for (const Pattern pattern :
           {Pattern::Empty, Pattern::Full, Pattern::Checkerboard, Pattern::SinglePixel, Pattern::RandomSparse})
        for (const Region& r : sparseRegions(w, h))
          for (const Sparse sparse : {Sparse::Off, Sparse::Rect, Sparse::Rle})
            for (const AlphaMode mode : {AlphaMode::Premultiplied, AlphaMode::Straight})
              for (const Side side : {Side::Front, Side::Behind}) {
                const Image incoming = sparseImage(format, w, h, pattern, rng);
                const Image base = sparseImage(format, w, h, Pattern::RandomSparse, rng);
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

TEST(CompositingCommon, aCompositorWithoutItsOwnRunBlendingGetsOneCallPerEncodedRegion) {
  std::mt19937 rng(34);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F}) {
    const Image incoming = sparseImage(format, 13, 11, Pattern::RandomSparse, rng);
    const Image base = sparseImage(format, 13, 11, Pattern::RandomSparse, rng);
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

std::string pasteError(std::vector<std::uint8_t> bytes, Image& image) {
  try {
    PasteEncoded(std::as_bytes(std::span(bytes)), Region{0, 0, 4, 2}, image);
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "no error";
}

std::vector<std::uint8_t> withCounts(std::vector<std::uint8_t> bytes, std::initializer_list<std::uint32_t> values,
                                     std::size_t pixelBytes) {
  for (const std::uint32_t v : values)
    for (int i = 0; i < 4; ++i) bytes.push_back(std::uint8_t(v >> (8 * i)));
  bytes.insert(bytes.end(), pixelBytes, 0x7F);
  return bytes;
}

TEST(CompositingCommon, malformedSparseRegionsAreRejectedBeforeAnyPixelIsWritten) {
  Image image(Image::Format::RGBA8, 4, 2);
  const std::string where = "sparse region 4x2+0+0 (RGBA8): ";
  EXPECT_EQ(pasteError({}, image), where + "0 bytes, shorter than the 4-byte header");
  EXPECT_EQ(pasteError({7, 0, 0, 0}, image), where + "mode 7 (expected 0 dense, 1 rect or 2 rle)");
  EXPECT_EQ(pasteError({2, 1, 0, 0}, image), where + "header bytes 1-3 are not zero");
  EXPECT_EQ(pasteError(withCounts({0, 0, 0, 0}, {}, 31), image), where + "dense: 31 pixel bytes, expected 32");
  EXPECT_EQ(pasteError(withCounts({1, 0, 0, 0}, {0, 0}, 0), image),
            where + "rect: 8 bytes after the header, expected at least 16");
  EXPECT_EQ(pasteError(withCounts({1, 0, 0, 0}, {3, 0, 2, 1}, 8), image), where + "rect 2x1+3+0 is outside the region");
  EXPECT_EQ(pasteError(withCounts({1, 0, 0, 0}, {0, 0, 2, 1}, 4), image),
            where + "rect 2x1+0+0: 4 pixel bytes, expected 8");
  EXPECT_EQ(pasteError(withCounts({2, 0, 0, 0}, {6, 3}, 12), image),
            where + "rle: run 0: reaches pixel 9, the region has 8");
  EXPECT_EQ(pasteError(withCounts({2, 0, 0, 0}, {1, 2}, 4), image),
            where + "rle: run 0: 2 active pixels need 8 bytes, 4 left");
  // A good first run, then five stray bytes: nothing is written.
  auto truncated = withCounts({2, 0, 0, 0}, {1, 1}, 4);
  truncated.insert(truncated.end(), 5, 0);
  EXPECT_EQ(pasteError(truncated, image), where + "rle: run 1: 5 bytes left, a run's counts take 8");
  const Image transparent(Image::Format::RGBA8, 4, 2);
  EXPECT_EQ(std::memcmp(image.Data(), transparent.Data(), image.ByteSize()), 0);
  // The same checks guard the compositor.
  try {
    CpuCompositor().OverEncoded(image, Region{0, 0, 4, 2}, std::as_bytes(std::span(truncated)), Side::Front);
    FAIL() << "no error";
  } catch (const DecodeError& e) {
    EXPECT_EQ(e.what(), where + "rle: run 1: 5 bytes left, a run's counts take 8");
  }
}

}  // namespace
}  // namespace aura
