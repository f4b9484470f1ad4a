#include <gtest/gtest.h>
#include <png.h>

#include <cstring>
#include <filesystem>
#include <vector>

#include "aura/Error.h"
#include "aura/Image.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

TEST(Image, anImageFromBytesCopiesThemAndChecksTheirSize) {
  std::vector<std::byte> bytes(2 * 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::byte(i * 7);
  const Image image(Image::Format::RGBA8, 2, 3, bytes);
  ASSERT_EQ(image.ByteSize(), bytes.size());
  EXPECT_EQ(std::memcmp(image.Data(), bytes.data(), bytes.size()), 0);
  EXPECT_NE(image.Data(), bytes.data());
  EXPECT_EQ(Image(Image::Format::RGBA32F, 1, 1, std::vector<std::byte>(16)).ByteSize(), 16u);
  try {
    Image(Image::Format::RGBA32F, 2, 3, bytes);
    FAIL() << "accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::Image(): 24 bytes for 2x3 pixels (expected 96)");
  }
}

TEST(Image, pngRoundTripKeepsPixelsAndOrientation) {
  Image img(Image::Format::RGBA8, 5, 3);
  img.Set(0, 0, Color(1, 0, 0, 1));        // bottom-left
  img.Set(4, 2, Color(0, 0, 0.5f, 0.5f));  // top-right: premultiplied blue at half alpha
  const std::string path = test::TempDir("ImageTest") + "/img.png";
  img.WritePng(path);
  const Image back = Image::ReadPng(path);
  ASSERT_EQ(back.Width(), 5u);
  ASSERT_EQ(back.Height(), 3u);
  EXPECT_EQ(back.At(0, 0), Color(1, 0, 0, 1));
  EXPECT_NEAR(back.At(4, 2).a, 128.0f / 255.0f, 1e-6);
  EXPECT_EQ(test::Compare(img, back).max, 0.0);
}

TEST(Image, writingAgainReplacesTheFileWholeAndLeavesNoPartialFile) {
  const std::string path = test::TempDir("ImageTestReplace") + "/frame.png";
  Image first(Image::Format::RGBA8, 4, 4), second(Image::Format::RGBA8, 4, 4);
  first.Set(1, 1, Color(1, 0, 0, 1));
  second.Set(2, 2, Color(0, 1, 0, 1));
  first.WritePng(path);
  second.WritePng(path);
  EXPECT_EQ(test::Compare(Image::ReadPng(path), second).max, 0.0);
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
}

TEST(Image, aWriteThatCannotStartNamesTheFilesAndKeepsThePreviousFrame) {
  const std::string path = test::TempDir("ImageTestKeep") + "/frame.png";
  Image first(Image::Format::RGBA8, 4, 4);
  first.Set(1, 1, Color(1, 0, 0, 1));
  first.WritePng(path);
  std::filesystem::create_directory(path + ".part");  // where the pixels would go
  try {
    Image(Image::Format::RGBA8, 4, 4).WritePng(path);
    FAIL() << "expected a FileError";
  } catch (const FileError& e) {
    EXPECT_STREQ(e.what(), (path + ": cannot open " + path + ".part for writing").c_str());
  }
  EXPECT_EQ(test::Compare(Image::ReadPng(path), first).max, 0.0);
  EXPECT_TRUE(std::filesystem::is_directory(path + ".part"));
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
    for (unsigned x = 0; x < 7; ++x) {
      const float a = float(x * y + 1) / 15.0f;  // premultiplied: colour <= alpha
      img.Set(x, y, Color(a * float(x) / 7.0f, a * float(y) / 3.0f, a * 0.123456f * float(x + y) / 2.0f, a));
    }
  const std::string path = test::TempDir("ImageTestFloat16") + "/f.png";
  img.WritePng(path);
  const Image back = Image::ReadPng(path);
  ASSERT_EQ(back.GetFormat(), Image::Format::RGBA32F);
  // Straight colour and alpha are each rounded to 1/65535; their product is
  // then within a step of the premultiplied value.
  EXPECT_LE(test::Compare(img, back).max, 1.0 / 65535.0 + 1e-7);
}

TEST(Image, straightAndPremultipliedBytesRoundTripExactly) {
  for (unsigned a = 0; a < 256; ++a)
    for (unsigned c = 0; c <= a; ++c)
      ASSERT_EQ(PremultipliedByte(StraightByte(std::uint8_t(c), std::uint8_t(a)), std::uint8_t(a)), c)
          << "colour " << c << " alpha " << a;
  EXPECT_EQ(StraightByte(13, 0), 0);
  EXPECT_EQ(StraightByte(200, 200), 255);
}

TEST(Image, pngFilesHoldStraightAlpha) {
  // The PNG format means straight alpha: a viewer must see the colour itself.
  Image img(Image::Format::RGBA8, 1, 1);
  const std::uint8_t premultiplied[4] = {8, 4, 2, 16};
  std::memcpy(img.Data(), premultiplied, 4);
  const std::string path = test::TempDir("ImageTestStraight") + "/s.png";
  img.WritePng(path);
  png_image file{};
  file.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&file, path.c_str()));
  file.format = PNG_FORMAT_RGBA;
  std::uint8_t raw[4] = {};
  ASSERT_TRUE(png_image_finish_read(&file, nullptr, raw, 0, nullptr));
  EXPECT_EQ(raw[0], 128);  // 8 / 16 of full scale
  EXPECT_EQ(raw[1], 64);
  EXPECT_EQ(raw[2], 32);
  EXPECT_EQ(raw[3], 16);
  EXPECT_EQ(test::Compare(Image::ReadPng(path), img).max, 0.0);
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
