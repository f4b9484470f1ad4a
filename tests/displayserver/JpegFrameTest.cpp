// The browser viewer's JPEG frames: top row first, over black, both formats.
#include "displayserver/JpegFrame.h"

#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <cstdlib>
#include <memory>

namespace aura {
namespace {

// RGB pixels of a JPEG, top row first.
std::vector<std::uint8_t> decode(const std::vector<std::uint8_t>& jpeg, int& w, int& h) {
  const std::unique_ptr<void, int (*)(tjhandle)> handle(tjInitDecompress(), tjDestroy);
  int subsampling = 0, colourspace = 0;
  EXPECT_EQ(tjDecompressHeader3(handle.get(), jpeg.data(), jpeg.size(), &w, &h, &subsampling, &colourspace), 0);
  std::vector<std::uint8_t> rgb(std::size_t(w) * h * 3);
  EXPECT_EQ(tjDecompress2(handle.get(), jpeg.data(), jpeg.size(), rgb.data(), w, 0, h, TJPF_RGB, 0), 0);
  return rgb;
}

bool near(const std::uint8_t* p, int r, int g, int b) {
  return std::abs(p[0] - r) <= 8 && std::abs(p[1] - g) <= 8 && std::abs(p[2] - b) <= 8;
}

TEST(JpegFrame, rowsComeTopFirstAndAlphaIsOverBlack) {
  // Rows are stored bottom-up: rows 0..7 are the bottom half.
  Image image(Image::Format::RGBA8, 16, 16);
  for (unsigned y = 0; y < 16; ++y)
    for (unsigned x = 0; x < 16; ++x)
      image.Set(x, y, y < 8 ? Color(0.0f, 0.0f, 0.5f, 0.5f) : Color(1.0f, 0.0f, 0.0f, 1.0f));
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = decode(EncodeJpeg(image, 95), w, h);
  ASSERT_EQ(w, 16);
  ASSERT_EQ(h, 16);
  EXPECT_TRUE(near(&rgb[(2 * 16 + 4) * 3], 255, 0, 0));   // the top: red
  EXPECT_TRUE(near(&rgb[(13 * 16 + 4) * 3], 0, 0, 128));  // the bottom: half-transparent blue over black
}

TEST(JpegFrame, floatFramesAreClampedToBytes) {
  Image image(Image::Format::RGBA32F, 8, 8);
  for (unsigned y = 0; y < 8; ++y)
    for (unsigned x = 0; x < 8; ++x) image.Set(x, y, Color(2.0f, 0.25f, -1.0f, 1.0f));
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = decode(EncodeJpeg(image, 95), w, h);
  EXPECT_TRUE(near(&rgb[(4 * 8 + 4) * 3], 255, 64, 0));
}

}  // namespace
}  // namespace aura
