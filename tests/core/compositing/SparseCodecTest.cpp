// The sparse codecs: every form's size and round trip, the dense fallback,
// and the checks on malformed bytes.
#include "core/compositing/Sparse.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "aura/Error.h"
#include "core/base/Bytes.h"
#include "core/compositing/CpuCompositor.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

constexpr std::size_t kSpareForTest = 8;

// The encoding the format (Sparse.h) prescribes: the header, then the
// sparse body unless the dense rows are smaller.
struct Expected {
  std::size_t bytes;
  std::uint8_t mode;
};

Expected expectedEncoding(Sparse sparse, const test::Census& c, const Region& r, std::size_t bpp) {
  const std::size_t dense = 4 + r.Pixels() * bpp;
  const std::size_t rect = 4 + 16 + c.bounds.Pixels() * bpp, rle = 4 + 8 * c.runs + c.active * bpp;
  if (sparse == Sparse::Rect && rect <= dense) return {rect, 1};
  if (sparse == Sparse::Rle && rle <= dense) return {rle, 2};
  return {dense, 0};
}

TEST(SparseCodec, sparseEncodingsRoundTripAndHaveTheSizeTheFormatGives) {
  std::mt19937 rng(31);
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{13u, 11u}, std::pair{64u, 3u}})
      for (const test::Pattern pattern :
           {test::Pattern::Empty, test::Pattern::Full, test::Pattern::Checkerboard, test::Pattern::SinglePixel, test::Pattern::RandomSparse})
        for (const Region& r : test::SparseRegions(w, h))
          for (const Sparse sparse : {Sparse::Off, Sparse::Rect, Sparse::Rle}) {
            const Image src = test::SparseImage(format, w, h, pattern, rng);
            const std::size_t bpp = src.BytesPerPixel();
            const test::Census c = test::CensusOf(src, r);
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
            Image marked = test::SparseImage(format, w, h, test::Pattern::Full, rng);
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

TEST(SparseCodec, rleFallsBackToDenseWhereRunsCostMoreThanTheyLeaveOut) {
  std::mt19937 rng(32);
  // 8x8 checkerboard, 32 active pixels in 29 runs (runs follow the packed
  // order, so three join across a row end). RGBA8: 4 + 29*8 + 32*4 = 364
  // bytes against 4 + 64*4 = 260 dense; RGBA32F: 4 + 29*8 + 32*16 = 748
  // against 1028.
  const Image board8 = test::SparseImage(Image::Format::RGBA8, 8, 8, test::Pattern::Checkerboard, rng);
  const auto bytes8 = EncodeRegion(board8, FullRegion(board8), Sparse::Rle);
  EXPECT_EQ(bytes8.size(), 260u);
  EXPECT_EQ(bytes8[0], std::byte{0});
  const Image boardF = test::SparseImage(Image::Format::RGBA32F, 8, 8, test::Pattern::Checkerboard, rng);
  const auto bytesF = EncodeRegion(boardF, FullRegion(boardF), Sparse::Rle);
  EXPECT_EQ(bytesF.size(), 748u);
  EXPECT_EQ(bytesF[0], std::byte{2});
  // A transparent image: the header alone (rle), the header and an empty rectangle (rect).
  const Image none(Image::Format::RGBA32F, 5, 3);
  EXPECT_EQ(EncodeRegion(none, FullRegion(none), Sparse::Rle).size(), 4u);
  EXPECT_EQ(EncodeRegion(none, FullRegion(none), Sparse::Rect).size(), 20u);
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

TEST(SparseCodec, malformedSparseRegionsAreRejectedBeforeAnyPixelIsWritten) {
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
