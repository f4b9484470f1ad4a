#include <gtest/gtest.h>

#include "aura/Error.h"
#include "aura/Texture.h"

namespace aura {
namespace {

struct FormatCase {
  const char* name;
  Texture::Format format;
  float tolerance;  // quantization of the format
  bool singleChannel;
};

class TexturePixel : public ::testing::TestWithParam<FormatCase> {};

TEST_P(TexturePixel, getSetRoundTripsInEveryDimension) {
  const FormatCase fc = GetParam();
  const Color c(0.25f, 0.5f, 0.75f, 0.125f);
  for (const glm::uvec3 size : {glm::uvec3(7, 0, 0), glm::uvec3(5, 3, 0), glm::uvec3(4, 3, 2)}) {
    Texture t(fc.format, size.x, size.y, size.z);
    const unsigned dim = size.z ? 3 : (size.y ? 2 : 1);
    EXPECT_EQ(t.Dimension(), dim);
    const glm::uvec3 at(size.x - 1, size.y ? size.y - 1 : 0, size.z ? size.z - 1 : 0);
    const auto before = t.Revision();
    t.Pixel(c, at.x, at.y, at.z);
    EXPECT_GT(t.Revision(), before);
    const Color back = t.Pixel(at.x, at.y, at.z);
    if (fc.singleChannel) {
      EXPECT_NEAR(back.r, c.r, fc.tolerance);
      EXPECT_EQ(back.g, back.r);
      EXPECT_EQ(back.b, back.r);
      EXPECT_EQ(back.a, 1.0f);
    } else {
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[i], c[i], fc.tolerance);
    }
    EXPECT_EQ(t.Pixel(0, 0, 0), fc.singleChannel ? Color(0, 0, 0, 1) : Color(0));
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, TexturePixel,
                         // Integer formats round to nearest: at most half a step, plus float slack.
                         ::testing::Values(FormatCase{"R8", Texture::Format::R8, 0.501f / 255, true},
                                           FormatCase{"R16", Texture::Format::R16, 0.501f / 65535, true},
                                           FormatCase{"R32F", Texture::Format::R32F, 0.0f, true},
                                           FormatCase{"RGBA8", Texture::Format::RGBA8, 0.501f / 255, false},
                                           FormatCase{"RGBA32F", Texture::Format::RGBA32F, 0.0f, false}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Texture, layoutIsXFastestThenYThenZ) {
  Texture t(Texture::Format::R8, 3, 2, 2);
  t.Pixel(Color(1.0f), 1, 1, 1);
  const auto& d = t.Data();
  ASSERT_EQ(d.size(), 12u);
  EXPECT_EQ(std::to_integer<int>(d[1 + 3 * 1 + 6 * 1]), 255);
}

TEST(Texture, integerFormatsClampAndRound) {
  Texture t(Texture::Format::R8, 2);
  t.Pixel(Color(1.7f), 0);
  t.Pixel(Color(-0.3f), 1);
  EXPECT_EQ(t.Pixel(0).r, 1.0f);
  EXPECT_EQ(t.Pixel(1).r, 0.0f);
}

TEST(Texture, outOfRangeAccessIsAUsageError) {
  Texture t(Texture::Format::R8, 4, 4, 4);
  try {
    t.Pixel(4, 0, 0);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::Texture::Pixel(): coordinates out of range");
  }
  EXPECT_THROW(Texture(Texture::Format::R8, 0), UsageError);
}

TEST(Texture, sizeWhoseByteCountWrapsIsAUsageError) {
  // 769546 x 494770 x 48448661 is 4 modulo 2^64: unchecked, this made a 4-byte texture.
  try {
    Texture(Texture::Format::R8, 769546, 494770, 48448661);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::Texture::Texture(): size 769546 x 494770 x 48448661 at 1 bytes per texel overflows");
  }
  EXPECT_EQ(Texture::DataSize(Texture::Format::RGBA32F, 3, 2, 0), 96u);
  EXPECT_EQ(Texture::DataSize(Texture::Format::R16, 1u << 31, 1u << 31, 4), std::nullopt);
}

TEST(Texture, cropKeepsVoxelsSpacingAndRange) {
  Texture t(Texture::Format::R16, 6, 5, 4);
  for (unsigned z = 0; z < 4; ++z)
    for (unsigned y = 0; y < 5; ++y)
      for (unsigned x = 0; x < 6; ++x) t.Pixel(Color(float(x + 6 * y + 30 * z) / 65535.0f), x, y, z);
  t.SetSpacing({0.5f, 0.5f, 2.0f});
  t.SetValueRange({-1024.0f, 3071.0f});
  const Texture c = t.Crop({1, 2, 1}, {4, 5, 3});
  EXPECT_EQ(c.Size(), glm::uvec3(3, 3, 2));
  EXPECT_EQ(c.Spacing(), t.Spacing());
  EXPECT_EQ(c.ValueRange(), t.ValueRange());
  for (unsigned z = 0; z < 2; ++z)
    for (unsigned y = 0; y < 3; ++y)
      for (unsigned x = 0; x < 3; ++x) EXPECT_EQ(c.Pixel(x, y, z), t.Pixel(x + 1, y + 2, z + 1));
  EXPECT_THROW(t.Crop({0, 0, 0}, {7, 1, 1}), UsageError);
}

TEST(Texture, orientationDefaultsToVoxelOrderAtTheOrigin) {
  const Texture t(Texture::Format::R8, 2, 2, 2);
  EXPECT_EQ(t.Direction(), glm::mat3(1.0f));
  EXPECT_EQ(t.Origin(), glm::vec3(0.0f));
}

TEST(Texture, cropKeepsDirectionAndMovesOriginToItsFirstTexel) {
  Texture t(Texture::Format::R8, 6, 5, 4);
  t.SetSpacing({0.5f, 2.0f, 4.0f});
  // x along -y, y along +x, z along -z (columns), first texel at (10, 20, 30).
  const glm::mat3 d(glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, -1));
  t.SetDirection(d);
  t.SetOrigin({10.0f, 20.0f, 30.0f});
  const Texture c = t.Crop({2, 1, 3}, {4, 5, 4});
  EXPECT_EQ(c.Direction(), d);
  // texel (2, 1, 3) at 10 + 1*2 in x, 20 - 2*0.5 in y, 30 - 3*4 in z
  EXPECT_EQ(c.Origin(), glm::vec3(12.0f, 19.0f, 18.0f));
}

}  // namespace
}  // namespace aura
