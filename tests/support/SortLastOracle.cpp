#include "support/SortLastOracle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "support/TestSupport.h"

namespace aura::test {

// A 24x20x16 uint16 volume with smooth structure in every direction, as
// MetaImage. 16-bit on purpose: llvmpipe (like GPUs) filters 8-bit textures
// with 8-bit weights, so where a brick's texture coordinate rounds apart
// from the whole volume's a sample moves by up to 1/256 of a voxel step,
// about 4e-4 after compositing, above the rgba32f tolerance; 16-bit
// textures are filtered in float. docs/sortlast.md explains it. Lopsided:
// 48x24x16, the same structure for x < 20 and 0 (clear under every preset)
// beyond, so that even cuts give the ranks very unequal work.
std::string WriteSyntheticVolume(const std::string& dir, bool lopsided) {
  const int nx = lopsided ? 48 : 24, ny = lopsided ? 24 : 20, nz = 16;
  std::ofstream raw(dir + "/vol.raw", std::ios::binary);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const double v = 128 + 60 * std::sin(0.35 * x + 0.3 * z) * std::cos(0.3 * y) + 50 * std::cos(0.4 * z - 0.25 * x);
        const auto u =
            lopsided && x >= 20 ? std::uint16_t(0) : std::uint16_t(std::clamp(std::lround(v * 257), 0L, 65535L));
        raw.put(char(u & 0xFF)).put(char(u >> 8));
      }
  std::ofstream mhd(dir + "/vol.mhd");
  mhd << "ObjectType = Image\nNDims = 3\nDimSize = " << nx << " " << ny << " " << nz
      << "\nElementType = MET_USHORT\n"
         "ElementSpacing = 1 1 1.5\nElementByteOrderMSB = False\nElementDataFile = vol.raw\n";
  return dir + "/vol.mhd";
}

namespace {

// The slave chain and the master's of every oracle scene.
constexpr const char* kViewports =
    "  <Viewport type=\"remote\"><Processor name=\"transmit\"/></Viewport>\n"
    "  <Viewport type=\"slave\"><Processor name=\"receive\"/><Processor name=\"forward\"/>"
    "<Processor name=\"sort_last\"/><Processor name=\"opengl\"/><Processor name=\"send_buffer\"/></Viewport>\n";

std::string displayAndServer(const std::string& dir, unsigned width, unsigned height) {
  return "  <Display width=\"" + std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" output=\"" +
         dir + "/reference/frame_%04d.png\"/>\n" + "  <Server timeoutMs=\"8000\" forward=\"tree\"/>\n";
}

}  // namespace

OracleScene WriteVolumeScene(const std::string& dir, const VolumeOracle& o) {
  std::ofstream cfg(dir + "/aura.cfg");
  cfg << "<Aura>\n"
      << displayAndServer(dir, o.width, o.height) << "  <Renderer slices=\"" << o.slices << "\" framebuffer=\"" << o.framebuffer
      << "\" method=\"" << o.method
      // Early termination would stop each brick's rays on their own; a
      // transparent background keeps every pixel's alpha in the comparison.
      << "\" earlyTermination=\"1\" background=\"0 0 0 0\"/>\n"
      << "  <SortLast mode=\"" << o.mode << "\" order=\"bsp\" premultiplied=\"" << (o.premultiplied ? "on" : "off")
      << "\" sparse=\"" << o.sparse << "\" compress=\"" << o.compress << "\" balance=\"" << o.balance
      << "\" transport=\"" << o.transport << "\" overlap=\"" << (o.overlap ? "on" : "off") << "\"/>\n"
      << kViewports << "</Aura>\n";
  // Along -y, oblique, and close on the diagonal (volume radius 1).
  OracleScene scene{dir, dir + "/aura.cfg",
                    {"aura-volume", "--volume", o.volume.empty() ? WriteSyntheticVolume(dir, o.lopsided) : o.volume,
                     "--tf", o.tf,
                     "--frames", std::to_string(kOracleFrames), "--eye", "0", "-3.5", "0", "--eye", "2.1", "-2.5",
                     "1.4", "--eye", "1.3", "1.15", "1.05"},
                    o.framebuffer,
                    false,
                    !o.volume.empty(),
                    o.transport == "mpi"};
  return scene;
}

OracleScene WriteStencilScene(const std::string& dir) {
  std::ofstream cfg(dir + "/aura.cfg");
  cfg << "<Aura>\n" << displayAndServer(dir, 96, 80) << "  <SortLast mode=\"stencil\"/>\n" << kViewports << "</Aura>\n";
  // Oblique, so that the boxes overlap (scene radius 1).
  return OracleScene{dir,
                     dir + "/aura.cfg",
                     {"aura-volume", "--boxes", "8", "--frames", std::to_string(kOracleFrames), "--eye", "2.1", "-2.5",
                      "1.4", "--eye", "-1.8", "-2.2", "-1.9", "--eye", "2.6", "1.3", "0.9"},
                     "rgba8",
                     true};
}

void RenderReference(const OracleScene& scene) {
  std::vector<std::string> alone = scene.app;
  alone[0] = Program("aura-volume");
  alone.insert(alone.end(), {"--config", scene.config});
  Process p(alone, scene.dir + "/reference.log");
  ASSERT_EQ(p.Wait(60), 0) << p.Log();
}

void RenderOnRanks(const OracleScene& scene, int ranks, const std::string& out, const std::vector<std::string>& sets) {
  std::vector<std::string> launch = {Program("aura-launch"), "-n", std::to_string(ranks), "--config", scene.config,
                                     "--display", "--out", scene.dir + "/" + out};
  for (const std::string& set : sets) launch.insert(launch.end(), {"--set", set});
  if (scene.mpirun) launch.push_back("--mpirun");
  launch.push_back("--");
  launch.insert(launch.end(), scene.app.begin(), scene.app.end());
  Process p(launch, scene.dir + "/" + out + ".log");
  ASSERT_EQ(p.Wait(120), 0) << p.Log();
  // A session that ends normally reports no failure.
  EXPECT_EQ(p.Log().find("without a goodbye"), std::string::npos) << p.Log();
}

Image OracleFrame(const std::string& folder, int f) {
  char name[32];
  std::snprintf(name, sizeof name, "/frame_%04d.png", f);
  return Image::ReadPng(folder + name);
}

bool SameImage(const Image& a, const Image& b) {
  return a.Width() == b.Width() && a.Height() == b.Height() && a.GetFormat() == b.GetFormat() &&
         std::memcmp(a.Data(), b.Data(), a.ByteSize()) == 0;
}

void ExpectMatchesReference(const OracleScene& scene, const std::string& folder, std::string reference) {
  if (reference.empty()) reference = scene.dir + "/reference";
  const bool wide = scene.framebuffer == "rgba32f";
  for (int f = 0; f < kOracleFrames; ++f) {
    SCOPED_TRACE("viewpoint " + std::to_string(f));
    const Image whole = OracleFrame(reference, f);
    const Image composited = OracleFrame(folder, f);
    if (scene.exact) {
      EXPECT_TRUE(SameImage(composited, whole)) << folder << " against " << reference;
      continue;
    }
    ASSERT_EQ(composited.GetFormat(), wide ? Image::Format::RGBA32F : Image::Format::RGBA8);
    unsigned covered = 0;
    for (unsigned y = 0; y < whole.Height(); ++y)
      for (unsigned x = 0; x < whole.Width(); ++x) covered += whole.At(x, y).a > 0.05f;
    EXPECT_GT(covered, whole.Width() * whole.Height() / 10) << "the reference frame is almost empty";
    const ImageDiff d = Compare(composited, whole);
    const auto at = [&](const Image& image) {
      const Color v = image.At(d.x, d.y);
      return "(" + std::to_string(v.r) + ", " + std::to_string(v.g) + ", " + std::to_string(v.b) + ", " +
             std::to_string(v.a) + ")";
    };
    const std::string where = d.Where() + ": " + at(composited) + " against " + at(whole);
    if (wide) {
      EXPECT_LE(d.max, 1e-4) << where;
    } else if (!scene.scan) {
      // Each rank rounds its float render to 8 bits once (half a step), and
      // each of the n - 1 `over`s rounds its result again, but a later blend
      // scales an earlier error by 1 - alpha: seen at most 2.6 steps at n = 8
      // (StrategyOracleTest), so 3 steps.
      std::printf("oracle %s frame %d: max %.2f/255, mean %.3f/255\n", folder.c_str(), f, d.max * 255, d.mean * 255);
      EXPECT_LE(d.max, 3.0 / 255) << where;
      EXPECT_LE(d.mean, 0.5 / 255) << where;
    } else {
      // A brick samples its cropped texture at coordinates that differ from
      // the whole's in the last float bits, and the sampler's subtexel
      // rounding then differs now and then. On the CT's bone edge, where
      // the value changes by half its range within a voxel, that moves a
      // pixel by up to 5/255 (seen: 1 pixel of 196,608 over 4/255). So:
      // rounding's 3/255 for all but 1 pixel in 10,000, and 6/255 at most.
      unsigned over = 0;
      for (unsigned y = 0; y < whole.Height(); ++y)
        for (unsigned x = 0; x < whole.Width(); ++x) {
          const Color a = composited.At(x, y), b = whole.At(x, y);
          for (int c = 0; c < 4; ++c)
            if (std::abs(a[c] - b[c]) > 3.5f / 255) {
              ++over;
              break;
            }
        }
      EXPECT_LE(over, whole.Width() * whole.Height() / 10000) << where;
      EXPECT_LE(d.max, 6.0 / 255) << where;
      EXPECT_LE(d.mean, 0.5 / 255) << where;
    }
  }
}

}  // namespace aura::test
