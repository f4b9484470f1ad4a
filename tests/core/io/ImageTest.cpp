#include <gtest/gtest.h>

#include "aura/Error.h"
#include "aura/Image.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

TEST(Image, pngRoundTripKeepsPixelsAndOrientation) {
  Image img(Image::Format::RGBA8, 5, 3);
  img.Set(0, 0, Color(1, 0, 0, 1));        // bottom-left
  img.Set(4, 2, Color(0, 0, 1, 0.5f));     // top-right
  const std::string path = test::TempDir("ImageTest") + "/img.png";
  img.WritePng(path);
  const Image back = Image::ReadPng(path);
  ASSERT_EQ(back.Width(), 5u);
  ASSERT_EQ(back.Height(), 3u);
  EXPECT_EQ(back.At(0, 0), Color(1, 0, 0, 1));
  EXPECT_NEAR(back.At(4, 2).a, 128.0f / 255.0f, 1e-6);
  EXPECT_EQ(test::Compare(img, back).max, 0.0);
}

TEST(Image, floatImagesAreClampedWhenWritten) {
  Image img(Image::Format::RGBA32F, 2, 1);
  img.Set(0, 0, Color(2.0f, -1.0f, 0.5f, 1.0f));
  EXPECT_EQ(img.At(0, 0), Color(2.0f, -1.0f, 0.5f, 1.0f));
  const std::string path = test::TempDir("ImageTestFloat") + "/f.png";
  img.WritePng(path);
  const Image back = Image::ReadPng(path);
  EXPECT_EQ(back.GetFormat(), Image::Format::RGBA32F);
  const Color c = back.At(0, 0);
  EXPECT_EQ(c.r, 1.0f);
  EXPECT_EQ(c.g, 0.0f);
  EXPECT_NEAR(c.b, 0.5f, 0.5f / 65535.0f);
}

TEST(Image, floatImagesRoundTripThrough16BitPngWithinHalfAStep) {
  Image img(Image::Format::RGBA32F, 7, 3);
  for (unsigned y = 0; y < 3; ++y)
    for (unsigned x = 0; x < 7; ++x)
      img.Set(x, y, Color(float(x) / 7.0f, float(y) / 3.0f, 0.123456f * float(x + y), float(x * y) / 12.0f));
  const std::string path = test::TempDir("ImageTestFloat16") + "/f.png";
  img.WritePng(path);
  const Image back = Image::ReadPng(path);
  ASSERT_EQ(back.GetFormat(), Image::Format::RGBA32F);
  EXPECT_LE(test::Compare(img, back).max, 0.5 / 65535.0 + 1e-7);
}

TEST(Image, readingAMissingPngNamesTheFile) {
  try {
    Image::ReadPng("/nonexistent/x.png");
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/x.png: cannot read PNG: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace aura
