// The volume renderer's promises (docs/rendering.md), for both methods where
// they share them: sampling changes quality and not the picture, empty-space
// skipping is exact, early termination stays within its bound, and shading
// follows the gradient.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Volume.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

std::shared_ptr<Geometry> volume(std::shared_ptr<Texture> texture, std::shared_ptr<TransferFunction> tf,
                                 const Box& box) {
  auto g = std::make_shared<Geometry>("volume");
  g->AddShape(std::make_shared<VolumeCube>(box));
  g->SetAppearance(std::make_shared<Appearance>());
  g->GetAppearance()->AddTexture(std::move(texture));
  g->GetAppearance()->SetTransferFunction(std::move(tf));
  return g;
}

// Blobs in a clear background: most blocks hold nothing the transfer
// function shows, so skipping has work to do.
std::shared_ptr<Texture> blobs() {
  const unsigned n = 48;
  auto t = std::make_shared<Texture>(Texture::Format::R16, n, n, n);
  for (unsigned z = 0; z < n; ++z)
    for (unsigned y = 0; y < n; ++y)
      for (unsigned x = 0; x < n; ++x) {
        const glm::vec3 p = (glm::vec3(x, y, z) + 0.5f) / float(n);
        const float a = std::exp(-glm::dot(p - glm::vec3(0.3f, 0.4f, 0.5f), p - glm::vec3(0.3f, 0.4f, 0.5f)) / 0.01f);
        const float b = std::exp(-glm::dot(p - glm::vec3(0.7f, 0.6f, 0.4f), p - glm::vec3(0.7f, 0.6f, 0.4f)) / 0.004f);
        t->Pixel(Color(std::min(1.0f, 0.9f * a + b)), x, y, z);
      }
  return t;
}

std::shared_ptr<TransferFunction> blobTransfer() {
  return std::make_shared<TransferFunction>(std::vector<TransferFunction::Point>{{0.0f, {0, 0, 0, 0}},
                                                                                 {0.3f, {0, 0, 0, 0}},
                                                                                 {0.5f, {1.0f, 0.5f, 0.2f, 0.3f}},
                                                                                 {0.8f, {0.9f, 0.9f, 1.0f, 0.9f}},
                                                                                 {1.0f, {1, 1, 1, 1}}},
                                         true);
}

Image renderBlobs(Config config) {
  Environment env(config, "default");
  Scene scene;
  scene.GetCamera()->LookAt({1.2f, 0.8f, 2.0f}, {0, 0, 0}, {0, 1, 0});
  scene.GetCamera()->SetPerspective(0.7f, 0.1f, 10.0f);
  scene.AddGraph(volume(blobs(), blobTransfer(), Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f)));
  return test::Render(env, scene);
}

// The CT head (ct-bone) in its physical box, seen from the front.
Image renderCtHead(const std::shared_ptr<Texture>& texture, const Config& config) {
  Environment env(config, "default");
  Scene scene;
  scene.GetCamera()->LookAt({0.0f, -3.2f, 0.6f}, {0, 0, 0}, {0, 0, 1});
  scene.GetCamera()->SetPerspective(0.6f, 0.1f, 20.0f);
  scene.AddGraph(volume(texture, std::make_shared<TransferFunction>(TransferFunctionPreset("ct-bone")),
                        VolumeBox(*texture, 2.0f)));
  return test::Render(env, scene);
}

TEST(VolumeRender, emptySpaceSkippingGivesTheImageWithoutIt) {
  for (const char* format : {"rgba32f", "rgba8"}) {
    SCOPED_TRACE(format);
    Config config = test::RenderConfig(format, 96, 96, "raycast");
    config.renderer.emptySpaceSkipping = false;
    const Image without = renderBlobs(config);
    config.renderer.emptySpaceSkipping = true;
    const Image with = renderBlobs(config);
    const test::ImageDiff d = test::Compare(with, without);
    std::printf("%s: skipping vs not: max %.3g\n", format, d.max);
    EXPECT_LE(d.max, 1.0 / 255) << d.Where();
    EXPECT_GT(test::Compare(without, Image(without.GetFormat(), 96, 96)).max, 0.5) << "the blobs must show";
  }
}

TEST(VolumeRender, earlyTerminationStaysWithinOneMinusItsThreshold) {
  Config config = test::RenderConfig("rgba32f", 96, 96, "raycast");
  const Image exact = renderBlobs(config);
  config.renderer.earlyTermination = 0.95f;
  const Image early = renderBlobs(config);
  const test::ImageDiff d = test::Compare(early, exact);
  std::printf("early termination at 0.95: max %.3g\n", d.max);
  // The rest of the ray could add at most what the remaining transparency lets through.
  EXPECT_LE(d.max, 0.05 + 1e-4) << d.Where();
  EXPECT_GT(d.max, 0.0) << "rays must stop early somewhere, or the test proves nothing";
}

// A ramp along x: the gradient, and so the normal, is +x everywhere.
std::shared_ptr<Texture> ramp() {
  auto t = std::make_shared<Texture>(Texture::Format::R32F, 16, 16, 16);
  for (unsigned z = 0; z < 16; ++z)
    for (unsigned y = 0; y < 16; ++y)
      for (unsigned x = 0; x < 16; ++x) t->Pixel(Color((float(x) + 0.5f) / 16.0f), x, y, z);
  return t;
}

struct VolumeRenderMethod : ::testing::TestWithParam<std::string> {};

TEST_P(VolumeRenderMethod, shadingOfAConstantGradientIsBlinnPhong) {
  const Color white(1.0f, 1.0f, 1.0f, 0.05f);
  auto tf = std::make_shared<TransferFunction>(std::vector<TransferFunction::Point>{{0.0f, white}, {1.0f, white}}, true);
  const auto render = [&](bool shading) {
    Config config = test::RenderConfig("rgba32f", 32, 32, GetParam());
    config.renderer.shading = shading;
    Environment env(config, "default");
    Scene scene;
    scene.GetCamera()->LookAt({0, 0, 3}, {0, 0, 0}, {0, 1, 0});
    scene.GetCamera()->SetOrthographic(2.0f, 0.5f, 10.0f);
    scene.AddGraph(volume(ramp(), tf, Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f)));
    auto light = std::make_shared<Light>("key");
    light->SetPosition(glm::vec4(1.0f, 0.0f, 1.0f, 0.0f));  // directional, 45 degrees from the normal
    light->SetAmbient(0.2f);
    scene.AddGraph(light);
    return test::Render(env, scene).At(16, 16);
  };
  const Color flat = render(false), lit = render(true);
  // n = +x, l = (1, 0, 1) / sqrt 2: every sample scales by ambient + n.l; the
  // specular term, (n.h)^32 with n.h = 0.38, is below 1e-13.
  const double factor = 0.2 + 1.0 / std::sqrt(2.0);
  ASSERT_GT(flat.a, 0.3f);
  EXPECT_NEAR(lit.a, flat.a, 1e-5);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(lit[i], factor * flat[i], 1e-4) << "channel " << i;
}

// The CT head at 128^2 in float, composited over black: the picture must
// converge, so sampling 2 is within 40 dB (or 2/255) of sampling 8 with ray
// casting. Slicing's samples lie a distance / cos apart along oblique rays,
// coarser than the ray caster's at the same setting: 38 dB there.
TEST_P(VolumeRenderMethod, theCtHeadConvergesWithSampling) {
  AURA_REQUIRE_DATA(ct, "ct-head.mhd");
  auto texture = LoadTexture(ct);
  const auto render = [&](float sampling) {
    Config config = test::RenderConfig("rgba32f", 128, 128, GetParam());
    config.renderer.sampling = sampling;
    return renderCtHead(texture, config);
  };
  const Image reference = render(8.0f), coarse = render(2.0f);
  const test::ImageDiff d = test::Compare(coarse, reference, 3);
  std::printf("%s CT sampling 2 vs 8: PSNR %.1f dB, max %.3g (%.1f/255)\n", GetParam().c_str(), d.Psnr(), d.max,
              d.max * 255);
  const double bound = GetParam() == "raycast" ? 40.0 : 38.0;
  EXPECT_TRUE(d.Psnr() >= bound || d.max <= 2.0 / 255) << d.Psnr() << " dB, max " << d.max;
  EXPECT_GT(test::Compare(reference, Image(reference.GetFormat(), 128, 128), 3).max, 0.3) << "the skull must show";
}

// How alike neighbouring pixels' errors are, once each 8x8 block's mean
// error is taken out: near 1 for bands across many pixels (rings), near 0
// for noise. The error is a - b in the premultiplied colour's sum.
double neighbourCorrelation(const Image& a, const Image& b) {
  const unsigned w = a.Width() / 8 * 8, h = a.Height() / 8 * 8;
  std::vector<double> e(std::size_t(w) * h);
  for (unsigned y = 0; y < h; ++y)
    for (unsigned x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) e[y * w + x] += double(a.At(x, y)[c]) - double(b.At(x, y)[c]);
  for (unsigned by = 0; by < h; by += 8)
    for (unsigned bx = 0; bx < w; bx += 8) {
      double mean = 0.0;
      for (unsigned y = by; y < by + 8; ++y)
        for (unsigned x = bx; x < bx + 8; ++x) mean += e[y * w + x] / 64.0;
      for (unsigned y = by; y < by + 8; ++y)
        for (unsigned x = bx; x < bx + 8; ++x) e[y * w + x] -= mean;
    }
  double xy = 0.0, xx = 0.0;
  for (unsigned y = 0; y + 1 < h; ++y)
    for (unsigned x = 0; x + 1 < w; ++x) {
      const double v = e[y * w + x];
      xy += v * (e[y * w + x + 1] + e[(y + 1) * w + x]) / 2.0;
      xx += v * v;
    }
  return xx > 0.0 ? xy / xx : 0.0;
}

// A ball whose edge is one voxel wide.
std::shared_ptr<Texture> ball() {
  const unsigned n = 48;
  auto t = std::make_shared<Texture>(Texture::Format::R16, n, n, n);
  for (unsigned z = 0; z < n; ++z)
    for (unsigned y = 0; y < n; ++y)
      for (unsigned x = 0; x < n; ++x) {
        const float r = glm::length(glm::vec3(x, y, z) + 0.5f - float(n) / 2.0f);
        t->Pixel(Color(std::clamp(0.5f + (0.4f * float(n) - r), 0.0f, 1.0f)), x, y, z);
      }
  return t;
}

// Refinement takes sub-samples only where a segment's ends show opacity,
// and at sampling 1 that is where the error lies: the CT head comes much
// nearer to sampling 8 with it than without.
TEST(VolumeRender, refinementBringsSamplingOneNearTheConvergedImage) {
  AURA_REQUIRE_DATA(ct, "ct-head.mhd");
  auto texture = LoadTexture(ct);
  const auto render = [&](float sampling, unsigned refinement) {
    Config config = test::RenderConfig("rgba32f", 128, 128, "raycast");
    config.renderer.sampling = sampling;
    config.renderer.refinement = refinement;
    return renderCtHead(texture, config);
  };
  const Image reference = render(8.0f, 1);
  const double plain = test::Compare(render(1.0f, 1), reference, 3).Psnr();
  const double refined = test::Compare(render(1.0f, 2), reference, 3).Psnr();
  std::printf("CT sampling 1 vs 8: %.1f dB, refinement 2: %.1f dB\n", plain, refined);
  EXPECT_GE(refined, 40.0);
  EXPECT_GE(refined, plain + 5.0);
}

// With one t_k for all pixels the samples lie on shells around the eye,
// and a thin surface shows where each shell meets it: rings, an error that
// neighbouring pixels share. A per-pixel offset turns it into noise.
TEST(VolumeRender, jitterTurnsRingsIntoNoise) {
  auto tf = std::make_shared<TransferFunction>(std::vector<TransferFunction::Point>{{0.0f, {0, 0, 0, 0}},
                                                                                    {0.45f, {0, 0, 0, 0}},
                                                                                    {0.5f, {1.0f, 0.9f, 0.8f, 0.9f}},
                                                                                    {0.55f, {0, 0, 0, 0}},
                                                                                    {1.0f, {0, 0, 0, 0}}},
                                                  true);
  const auto render = [&](float sampling, bool jitter) {
    Config config = test::RenderConfig("rgba32f", 128, 128, "raycast");
    config.renderer.sampling = sampling;
    config.renderer.jitter = jitter;
    // Pre-integrated, the thin peak makes smooth rings that this measure
    // sees; point samples alias it into a moire that it sees less (0.03).
    config.renderer.preIntegration = true;
    Environment env(config, "default");
    Scene scene;
    scene.GetCamera()->LookAt({0.3f, 0.4f, 1.1f}, {0, 0, 0}, {0, 1, 0});
    scene.GetCamera()->SetPerspective(1.0f, 0.05f, 10.0f);
    scene.AddGraph(volume(ball(), tf, Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f)));
    return test::Render(env, scene);
  };
  const Image reference = render(8.0f, true), rings = render(1.0f, false), noise = render(1.0f, true);
  ASSERT_GT(test::Compare(reference, Image(reference.GetFormat(), 128, 128), 3).max, 0.3) << "the ball must show";
  EXPECT_EQ(test::Compare(noise, render(1.0f, true)).max, 0.0) << "the offsets must not change from frame to frame";
  const double without = neighbourCorrelation(rings, reference), with = neighbourCorrelation(noise, reference);
  std::printf("neighbour correlation of the error at sampling 1: %.3f without jitter, %.3f with\n", without, with);
  // Seen: 0.106 without, 0.007 with.
  EXPECT_GT(without, 0.08) << "the view must show the rings, or the test proves nothing";
  EXPECT_LT(with, 0.25 * without);
}

INSTANTIATE_TEST_SUITE_P(Methods, VolumeRenderMethod, ::testing::Values("raycast", "slicing"));

}  // namespace
}  // namespace aura
