#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "aura/Image.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

using Result = test::CommandResult;

Result run(const std::string& args) {
  return test::RunCommand(std::string(AURA_BINARY_DIR) + "/apps/aura-volume " + args + " 2>&1");
}

const std::string kConfig = std::string("--config ") + AURA_SOURCE_DIR + "/config/aura.cfg";

TEST(AuraVolume, rendersTheCtHeadToNonBlankPngs) {
  AURA_REQUIRE_DATA(ct, "ct-head.mhd");
  const std::string out = test::TempDir("AuraVolumeCt");
  const Result r = run(kConfig + " --volume " + ct + " --tf ct-bone --frames 2 --size 160x128 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"frame_0000.png", "frame_0001.png"}) {
    const Image img = Image::ReadPng(out + "/" + name);
    ASSERT_EQ(img.Width(), 160u);
    ASSERT_EQ(img.Height(), 128u);
    // The skull covers a good part of the image; the corners show the
    // default background, opaque black, and so does every pixel's alpha.
    unsigned covered = 0;
    float brightest = 0.0f;
    for (unsigned y = 0; y < img.Height(); ++y)
      for (unsigned x = 0; x < img.Width(); ++x) {
        const Color c = img.At(x, y);
        ASSERT_EQ(c.a, 1.0f) << name << " (" << x << ", " << y << ")";
        if (c.r + c.g + c.b > 0.3f) ++covered;
        brightest = std::max(brightest, c.r);
      }
    const double fraction = double(covered) / (img.Width() * img.Height());
    EXPECT_GT(fraction, 0.10) << name;
    EXPECT_LT(fraction, 0.90) << name;
    EXPECT_GT(brightest, 0.5f) << name;
    EXPECT_EQ(img.At(0, 0), Color(0.0f, 0.0f, 0.0f, 1.0f)) << name;
    EXPECT_EQ(img.At(img.Width() - 1, img.Height() - 1), Color(0.0f, 0.0f, 0.0f, 1.0f)) << name;
  }
  EXPECT_NE(r.output.find("2 frames, median"), std::string::npos) << r.output;
}

TEST(AuraVolume, helpDocumentsEveryOption) {
  const Result r = run("--help");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* opt : {"--volume", "--tf", "--config", "--frames", "--size", "--out", "--set", "--window",
                          "--raw-size", "--raw-type", "--raw-header", "--raw-big-endian"})
    EXPECT_NE(r.output.find(opt), std::string::npos) << opt;
}

TEST(AuraVolume, missingVolumeFileIsAnErrorNamingIt) {
  const Result r = run(kConfig + " --volume /nonexistent/head.mhd --frames 1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("aura-volume: error: /nonexistent/head.mhd"), std::string::npos) << r.output;
}

TEST(AuraVolume, badOverrideIsAConfigErrorNamingTheAttribute) {
  const Result r = run(kConfig + " --volume x.mhd --set Renderer.framebuffer=rgb9");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("Renderer.framebuffer: bad value \"rgb9\""), std::string::npos) << r.output;
}

TEST(AuraVolume, missingRequiredVolumeOptionIsAUsageMessage) {
  const Result r = run(kConfig);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--volume is required"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace aura
