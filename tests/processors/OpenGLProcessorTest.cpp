#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/RenderTarget.h"
#include "processors/OpenGLProcessor.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

std::shared_ptr<Texture> constantTexture(float value) {
  auto texture = std::make_shared<Texture>(Texture::Format::R32F, 4, 4, 4);
  for (unsigned z = 0; z < 4; ++z)
    for (unsigned y = 0; y < 4; ++y)
      for (unsigned x = 0; x < 4; ++x) texture->Pixel(Color(value), x, y, z);
  return texture;
}

std::shared_ptr<TransferFunction> constantTransfer(const Color& c) {
  return std::make_shared<TransferFunction>(std::vector<TransferFunction::Point>{{0.0f, c}, {1.0f, c}}, true);
}

std::shared_ptr<Geometry> volumeGeometry(std::shared_ptr<VolumeCube> cube, std::shared_ptr<Texture> texture,
                                         std::shared_ptr<TransferFunction> tf) {
  auto geometry = std::make_shared<Geometry>("volume");
  geometry->AddShape(std::move(cube));
  geometry->SetAppearance(std::make_shared<Appearance>());
  geometry->GetAppearance()->AddTexture(std::move(texture));
  geometry->GetAppearance()->SetTransferFunction(std::move(tf));
  return geometry;
}

// The unit cube around the origin seen along -z by an orthographic camera.
void lookAlongMinusZ(Scene& scene) {
  scene.GetCamera()->LookAt({0, 0, 2}, {0, 0, 0}, {0, 1, 0});
  scene.GetCamera()->SetOrthographic(2.0f, 0.5f, 10.0f);
}

// Both methods must pass every test of the volume renderer.
struct OpenGLProcessorMethod : ::testing::TestWithParam<std::string> {
  Config config(const std::string& format, unsigned width, unsigned height) const {
    return test::RenderConfig(format, width, height, GetParam());
  }
};

std::shared_ptr<TransferFunction> withUnit(std::shared_ptr<TransferFunction> tf, float unit) {
  tf->SetOpacityUnit(unit);
  return tf;
}

// A slab z in [-0.5, 0.5) of constant density: 64 global samples at distance 1/64 lie in it.
Color renderSlab(Environment& env, const Color& tfColor, float distance, float opacityUnit) {
  Scene scene;
  lookAlongMinusZ(scene);
  auto cube = std::make_shared<VolumeCube>(Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f));
  cube->SetSampleDistance(distance);
  scene.AddGraph(volumeGeometry(cube, constantTexture(1.0f), withUnit(constantTransfer(tfColor), opacityUnit)));
  const Image image = test::Render(env, scene);
  return image.At(image.Width() / 2, image.Height() / 2);
}

TEST_P(OpenGLProcessorMethod, uniformSlabAccumulatesAnalyticOpacity) {
  const Color tf(0.2f, 0.6f, 1.0f, 0.05f);
  // Thickness L = 1 at opacity unit Delta: 1 - (1 - a)^(L / Delta), the colour scaled alike.
  // rgba8 only where each slice's alpha is a itself: at Delta = 1/16 every one of the 64
  // slices adds 0.0127, which 8 bits round to 3/255, 8% too little (see docs/rendering.md).
  const struct {
    const char* format;
    float unit;
    double tolerance;
  } cases[] = {{"rgba32f", 1.0f / 64, 1e-4}, {"rgba32f", 1.0f / 16, 1e-4}, {"rgba8", 1.0f / 64, 2.0 / 255}};
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.format) + " unit " + std::to_string(c.unit));
    Environment env(config(c.format, 64, 64), "default");
    const double alpha = 1.0 - std::pow(1.0 - tf.a, 1.0 / c.unit);
    const Color pixel = renderSlab(env, tf, 1.0f / 64, c.unit);
    EXPECT_NEAR(pixel.a, alpha, c.tolerance);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(pixel[i], tf[i] * alpha, c.tolerance) << "channel " << i;
  }
}

TEST_P(OpenGLProcessorMethod, halvingTheSampleDistanceKeepsTheOpacity) {
  Environment env(config("rgba32f", 64, 64), "default");
  const Color tf(1.0f, 0.5f, 0.25f, 0.1f);
  const Color coarse = renderSlab(env, tf, 1.0f / 64, 1.0f / 64);
  const Color fine = renderSlab(env, tf, 1.0f / 128, 1.0f / 64);
  EXPECT_GT(coarse.a, 0.99f);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(coarse[i], fine[i], 1e-4) << "channel " << i;
}

TEST_P(OpenGLProcessorMethod, perspectiveRaysCorrectOpacityForTheirObliqueSpacing) {
  // A ray at angle theta to the view direction crosses a slab of thickness L along z over
  // L / cos(theta), so it gives 1 - (1 - a)^(L / (unit cos(theta))).
  Environment env(config("rgba32f", 64, 64), "default");
  Scene scene;
  scene.GetCamera()->LookAt({0, 0, 2}, {0, 0, 0}, {0, 1, 0});
  scene.GetCamera()->SetPerspective(1.2f, 0.5f, 10.0f);
  auto cube = std::make_shared<VolumeCube>(Box(-4.0f, -4.0f, -0.5f, 4.0f, 4.0f, 0.5f));
  cube->SetSampleDistance(1.0f / 64);
  const float a = 0.02f;
  scene.AddGraph(
      volumeGeometry(cube, constantTexture(1.0f), withUnit(constantTransfer(Color(1, 1, 1, a)), 1.0f / 64)));
  const Image image = test::Render(env, scene);
  // Pixel (56, 32): its ray direction in view space follows from the projection.
  const double ndcX = (56.5 / 64) * 2 - 1;
  const double tanHalf = std::tan(0.6);
  const double cosTheta =
      1.0 / std::sqrt(1.0 + ndcX * ndcX * tanHalf * tanHalf + (0.5 / 32 * tanHalf) * (0.5 / 32 * tanHalf));
  const double alpha = 1.0 - std::pow(1.0 - a, 64.0 / cosTheta);
  if (GetParam() == "slicing") {
    // The samples along the ray are still the 64 planes; only their weight changes.
    EXPECT_NEAR(image.At(56, 32).a, alpha, 1e-4);
  } else {
    // The ray holds L / (distance cos) samples, rounded either way: one sample's opacity.
    EXPECT_NEAR(image.At(56, 32).a, alpha, 1.0 - std::pow(1.0 - a, 1.0 / cosTheta));
  }
}

TEST_P(OpenGLProcessorMethod, emptyTransferFunctionRendersNothing) {
  Environment env(config("rgba32f", 32, 32), "default");
  Scene scene;
  lookAlongMinusZ(scene);
  auto cube = std::make_shared<VolumeCube>(Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f));
  scene.AddGraph(volumeGeometry(cube, constantTexture(1.0f), std::make_shared<TransferFunction>()));
  const Image image = test::Render(env, scene);
  for (unsigned y = 0; y < image.Height(); ++y)
    for (unsigned x = 0; x < image.Width(); ++x) ASSERT_EQ(image.At(x, y), Color(0.0f)) << x << "," << y;
}

TEST_P(OpenGLProcessorMethod, missingTransferFunctionMeansNormalizedGrayscale) {
  // grayscale: value v -> (v, v, v, v / 2). Texel 0.5 -> (0.5, 0.5, 0.5, 0.25) per opacity
  // unit, by default the voxel spacing: 1/4 here.
  Environment env(config("rgba32f", 32, 32), "default");
  Scene scene;
  lookAlongMinusZ(scene);
  auto cube = std::make_shared<VolumeCube>(Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f));
  cube->SetSampleDistance(1.0f / 64);
  scene.AddGraph(volumeGeometry(cube, constantTexture(0.5f), nullptr));
  const Color c = test::Render(env, scene).At(16, 16);
  const double alpha = 1.0 - std::pow(0.75, 4.0);
  EXPECT_NEAR(c.a, alpha, 1e-4);
  EXPECT_NEAR(c.r, 0.5 * alpha, 1e-4);
}

TEST(OpenGLProcessor, rendersOverTransparentBlackWhateverTheBackground) {
  // The background goes under the finished frame (present, the display), never under a
  // brick, which would hide the bricks behind it.
  Config config = test::RenderConfig("rgba32f", 16, 8);
  const float background[4] = {0.25f, 0.5f, 0.75f, 1.0f};
  std::copy(background, background + 4, config.renderer.background);
  Environment env(config, "default");
  Scene scene;
  const Image image = test::Render(env, scene);
  for (unsigned y = 0; y < image.Height(); ++y)
    for (unsigned x = 0; x < image.Width(); ++x) ASSERT_EQ(image.At(x, y), Color(0.0f));
}

// ---------------------------------------------------------------------------
// Slicing consistency: two bricks composited equal the whole volume.

constexpr glm::uvec3 kGrid{40, 36, 32};
constexpr unsigned kSplit = 17;  // voxels [0, 17) in brick 0, [17, 40) in brick 1

std::shared_ptr<Texture> smoothTexture(Texture::Format format) {
  auto texture = std::make_shared<Texture>(format, kGrid.x, kGrid.y, kGrid.z);
  for (unsigned z = 0; z < kGrid.z; ++z)
    for (unsigned y = 0; y < kGrid.y; ++y)
      for (unsigned x = 0; x < kGrid.x; ++x) {
        const glm::vec3 p = (glm::vec3(x, y, z) + 0.5f) / glm::vec3(kGrid);
        const float v = 0.5f + 0.25f * std::sin(6.0f * p.x + 1.0f) * std::cos(5.0f * p.y) +
                        0.2f * std::sin(7.0f * p.z + 3.0f * p.x);
        texture->Pixel(Color(v), x, y, z);
      }
  return texture;
}

std::shared_ptr<TransferFunction> rampTransfer() {
  return std::make_shared<TransferFunction>(
      std::vector<TransferFunction::Point>{{0.0f, {0.0f, 0.0f, 0.0f, 0.0f}},
                                           {0.35f, {1.0f, 0.4f, 0.1f, 0.06f}},
                                           {0.6f, {0.2f, 0.8f, 0.3f, 0.3f}},
                                           {0.8f, {0.9f, 0.9f, 1.0f, 0.6f}},
                                           {1.0f, {1.0f, 1.0f, 1.0f, 0.8f}}},
      true);
}

const Box kWhole(-0.5f, -0.4f, -0.35f, 0.5f, 0.4f, 0.35f);
const float kSplitX = kWhole.min.x + (kWhole.max.x - kWhole.min.x) * float(kSplit) / float(kGrid.x);

struct View {
  const char* name;
  bool orthographic;
  glm::vec3 eye, center;
};

const View kViews[] = {
    {"orthographic", true, {0.9f, 0.6f, 1.6f}, {0.0f, 0.0f, 0.0f}},
    {"oblique", false, {1.4f, 0.9f, 1.8f}, {0.0f, 0.0f, 0.0f}},
    // Inside the bounding sphere, in front of the split plane and looking across it.
    {"close", false, {0.45f, 0.25f, 0.6f}, {-0.3f, -0.05f, -0.1f}},
};

std::shared_ptr<Camera> camera(const View& view) {
  auto c = std::make_shared<Camera>("camera");
  c->LookAt(view.eye, view.center, {0, 1, 0});
  if (view.orthographic)
    c->SetOrthographic(1.6f, 0.1f, 10.0f);
  else
    c->SetPerspective(0.9f, 0.05f, 10.0f);
  return c;
}

// The brick on the eye's side of the split plane is in front.
bool secondBrickInFront(const View& view) {
  if (view.orthographic) return (view.center - view.eye).x < 0.0f;
  return view.eye.x > kSplitX;
}

Image renderCube(Environment& env, const View& view, std::shared_ptr<VolumeCube> cube,
                 std::shared_ptr<Texture> texture) {
  Scene scene;
  scene.SetCamera(camera(view));
  scene.AddGraph(volumeGeometry(std::move(cube), std::move(texture), rampTransfer()));
  return test::Render(env, scene);
}

// front over back, premultiplied, rounded into the format of the whole render.
Image compositeOver(const Image& front, const Image& back) {
  Image out(front.GetFormat(), front.Width(), front.Height());
  for (unsigned y = 0; y < out.Height(); ++y)
    for (unsigned x = 0; x < out.Width(); ++x) {
      const Color f = front.At(x, y), b = back.At(x, y);
      out.Set(x, y, f + b * (1.0f - f.a));
    }
  return out;
}

struct Bricks {
  std::shared_ptr<VolumeCube> cube[2];
  std::shared_ptr<Texture> texture[2];
};

// The whole's sampling, set explicitly as CropSceneToBrick does.
std::shared_ptr<VolumeCube> brickCube(const VolumeCube& whole, const Box& box, const Box& textureBox) {
  auto cube = std::make_shared<VolumeCube>(box);
  cube->SetSampleDistance(whole.SampleDistance());
  cube->SetVoxelSpacing(whole.VoxelSpacing());
  cube->SetTextureBox(textureBox);
  return cube;
}

// Sub boxes of the one texture, with the matching part of [0, 1] as texture box.
Bricks uncroppedBricks(const VolumeCube& whole, const std::shared_ptr<Texture>& texture) {
  const float t = float(kSplit) / float(kGrid.x);
  Bricks b;
  b.cube[0] =
      brickCube(whole, Box(kWhole.min, {kSplitX, kWhole.max.y, kWhole.max.z}), Box({0, 0, 0}, {t, 1, 1}));
  b.cube[1] =
      brickCube(whole, Box({kSplitX, kWhole.min.y, kWhole.min.z}, kWhole.max), Box({t, 0, 0}, {1, 1, 1}));
  b.texture[0] = b.texture[1] = texture;
  return b;
}

// Each brick gets its own voxels plus two ghost layers on the inner face (a
// sample's segment end and its gradient reach past it); the texture box keeps
// every voxel centre where it was in the whole volume.
Bricks croppedBricks(const VolumeCube& whole, const Texture& texture) {
  constexpr unsigned kGhost = 2;
  const unsigned n0 = kSplit + kGhost, n1 = kGrid.x - kSplit + kGhost;
  Bricks b;
  b.texture[0] = std::make_shared<Texture>(texture.Crop({0, 0, 0}, {n0, kGrid.y, kGrid.z}));
  b.texture[1] = std::make_shared<Texture>(texture.Crop({kSplit - kGhost, 0, 0}, kGrid));
  b.cube[0] = brickCube(whole, Box(kWhole.min, {kSplitX, kWhole.max.y, kWhole.max.z}),
                        Box({0, 0, 0}, {float(kSplit) / float(n0), 1, 1}));
  b.cube[1] = brickCube(whole, Box({kSplitX, kWhole.min.y, kWhole.min.z}, kWhole.max),
                        Box({float(kGhost) / float(n1), 0, 0}, {1, 1, 1}));
  return b;
}

struct OpenGLProcessorBricks : ::testing::TestWithParam<std::tuple<std::string, std::string, bool>> {};

TEST_P(OpenGLProcessorBricks, twoBricksCompositedEqualTheWholeVolume) {
  const auto& [method, format, cropped] = GetParam();
  Environment env(test::RenderConfig(format, 96, 72, method), "default");
  const auto texture = smoothTexture(Texture::Format::R16);
  const auto whole = std::make_shared<VolumeCube>(kWhole);
  // The whole volume's sampling, as a brick must share it.
  whole->SetSampleDistance(glm::length(kWhole.Size()) / 80.0f);
  whole->SetVoxelSpacing(kWhole.Size().x / float(kGrid.x));
  const Bricks bricks = cropped ? croppedBricks(*whole, *texture) : uncroppedBricks(*whole, texture);
  for (const View& view : kViews) {
    SCOPED_TRACE(view.name);
    const Image reference = renderCube(env, view, whole, texture);
    const Image part0 = renderCube(env, view, bricks.cube[0], bricks.texture[0]);
    const Image part1 = renderCube(env, view, bricks.cube[1], bricks.texture[1]);
    const Image composite =
        secondBrickInFront(view) ? compositeOver(part1, part0) : compositeOver(part0, part1);

    // Both bricks must contribute, or the test proves nothing.
    double sum0 = 0, sum1 = 0, sumAll = 0;
    for (unsigned y = 0; y < reference.Height(); ++y)
      for (unsigned x = 0; x < reference.Width(); ++x) {
        sum0 += part0.At(x, y).a;
        sum1 += part1.At(x, y).a;
        sumAll += reference.At(x, y).a;
      }
    EXPECT_GT(sum0, 0.05 * sumAll);
    EXPECT_GT(sum1, 0.05 * sumAll);

    const test::ImageDiff diff = test::Compare(composite, reference);
    // rgba8 rounds every slice in both renders, differently; at 80 slices the
    // drift stays under 4/255 (at 112 slices one pixel reaches 5/255). Ray
    // casting accumulates in float and rounds once.
    if (format == "rgba32f") {
      EXPECT_LE(diff.max, 1e-4);
    } else {
      EXPECT_LE(diff.max, 4.0 / 255);
      EXPECT_LE(diff.mean, 0.5 / 255);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, OpenGLProcessorBricks,
                         ::testing::Combine(::testing::Values("raycast", "slicing"),
                                            ::testing::Values("rgba32f", "rgba8"), ::testing::Bool()),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param) +
                                  (std::get<2>(info.param) ? "_cropped" : "_uncropped");
                         });

// ---------------------------------------------------------------------------
// Meshes

TEST_P(OpenGLProcessorMethod, meshInFrontOccludesTheVolumeWithShadedColourAndDepth) {
  Environment env(config("rgba32f", 64, 64), "default");
  for (bool headlight : {false, true}) {
    SCOPED_TRACE(headlight ? "headlight" : "scene light");
    Scene scene;
    const glm::vec3 eye(0, 0, 3);
    scene.GetCamera()->LookAt(eye, {0, 0, 0}, {0, 1, 0});
    scene.GetCamera()->SetPerspective(0.8f, 0.5f, 10.0f);
    auto cube = std::make_shared<VolumeCube>(Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f));
    scene.AddGraph(volumeGeometry(cube, constantTexture(1.0f), constantTransfer(Color(1, 0, 0, 0.5f))));

    auto box = std::make_shared<Geometry>("box");
    box->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(-0.2f, -0.2f, 0.6f, 0.2f, 0.2f, 0.8f))));
    box->SetAppearance(std::make_shared<Appearance>());
    Material material;
    material.diffuse = Color(0.5f, 0.3f, 0.2f, 1.0f);
    material.specular = Color(0.1f, 0.2f, 0.3f, 1.0f);
    material.shininess = 8.0f;
    box->GetAppearance()->SetMaterial(material);
    scene.AddGraph(box);
    glm::vec3 toLight(0, 0, 1);  // the headlight shines along the view direction
    float ambient = 0.2f;
    if (!headlight) {
      auto light = std::make_shared<Light>("sun");
      toLight = glm::vec3(0.0f, 0.6f, 0.8f);
      ambient = 0.1f;
      light->SetPosition(glm::vec4(toLight, 0.0f));
      light->SetAmbient(ambient);
      scene.AddGraph(light);
    }
    const Image image = test::Render(env, scene);
    const std::vector<float> depth = env.Target().ReadDepth();

    // The centre pixel's ray meets the front face z = 0.8 at p.
    const glm::mat4 viewProjection =
        scene.GetCamera()->ProjectionMatrix(1.0f) * scene.GetCamera()->ViewMatrix();
    const glm::mat4 inverse = glm::inverse(viewProjection);
    const float ndc = 32.5f / 64 * 2 - 1;
    const glm::vec4 far = inverse * glm::vec4(ndc, ndc, 1, 1);
    const glm::vec3 ray = glm::normalize(glm::vec3(far) / far.w - eye);
    const glm::vec3 p = eye + ray * ((0.8f - eye.z) / ray.z);
    const glm::vec3 n(0, 0, 1), v = glm::normalize(eye - p), h = glm::normalize(toLight + v);
    const glm::vec3 expected = glm::vec3(material.diffuse) * (ambient + glm::dot(n, toLight)) +
                               glm::vec3(material.specular) * std::pow(glm::dot(n, h), material.shininess);
    const Color c = image.At(32, 32);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c[i], expected[i], 1e-4) << "channel " << i;
    EXPECT_EQ(c.a, 1.0f);

    const glm::vec4 clip = viewProjection * glm::vec4(p, 1.0f);
    EXPECT_NEAR(depth[32 * 64 + 32], 0.5f * clip.z / clip.w + 0.5f, 1e-4);
    // Beside the box the volume shows, drawn without depth.
    EXPECT_GT(image.At(20, 32).a, 0.5f);
    EXPECT_GT(image.At(20, 32).r, 0.5f);
    EXPECT_EQ(depth[32 * 64 + 20], 1.0f);
  }
}

TEST_P(OpenGLProcessorMethod, volumeInFrontOfMeshBlendsOverIt) {
  Environment env(config("rgba32f", 32, 32), "default");
  Scene scene;
  lookAlongMinusZ(scene);
  auto cube = std::make_shared<VolumeCube>(Box(-0.5f, -0.5f, 0.0f, 0.5f, 0.5f, 0.5f));
  cube->SetSampleDistance(1.0f / 64);
  const float a = 0.02f;
  scene.AddGraph(
      volumeGeometry(cube, constantTexture(1.0f), withUnit(constantTransfer(Color(0, 0, 1, a)), 1.0f / 64)));
  auto wall = std::make_shared<Geometry>("wall");
  wall->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(Box(-1.0f, -1.0f, -0.6f, 1.0f, 1.0f, -0.4f))));
  Material material;
  material.diffuse = Color(1.0f, 0.0f, 0.0f, 1.0f);
  material.specular = Color(0.0f);
  wall->SetAppearance(std::make_shared<Appearance>());
  wall->GetAppearance()->SetMaterial(material);
  scene.AddGraph(wall);
  const Color c = test::Render(env, scene).At(16, 16);
  // 32 samples of the slab over a red wall lit by the headlight (1.2 clamps to 1).
  const double alpha = 1.0 - std::pow(1.0 - a, 32.0);
  EXPECT_NEAR(c.b, alpha, 1e-4);
  EXPECT_NEAR(c.r, 1.0 - alpha, 1e-4);
  EXPECT_NEAR(c.a, 1.0, 1e-6);
}

TEST_P(OpenGLProcessorMethod, changedTextureIsUploadedAgain) {
  Environment env(config("rgba32f", 16, 16), "default");
  Scene scene;
  lookAlongMinusZ(scene);
  auto cube = std::make_shared<VolumeCube>(Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f));
  auto texture = constantTexture(0.0f);
  auto tf = std::make_shared<TransferFunction>(
      std::vector<TransferFunction::Point>{{0.0f, {0, 0, 0, 0}}, {1.0f, {1, 1, 1, 0.5f}}}, true);
  scene.AddGraph(volumeGeometry(cube, texture, tf));
  EXPECT_EQ(test::Render(env, scene).At(8, 8).a, 0.0f);
  for (unsigned z = 0; z < 4; ++z)
    for (unsigned y = 0; y < 4; ++y)
      for (unsigned x = 0; x < 4; ++x) texture->Pixel(Color(1.0f), x, y, z);
  EXPECT_GT(test::Render(env, scene).At(8, 8).a, 0.9f);
  // Assignment copies the (equal) revision too: the contents must still be noticed.
  const std::uint64_t revision = tf->Revision();
  *tf = TransferFunction();
  ASSERT_EQ(tf->Revision(), revision);
  EXPECT_EQ(test::Render(env, scene).At(8, 8).a, 0.0f);
}

TEST(OpenGLProcessor, parametersAreRejected) {
  Config config = test::RenderConfig("rgba8", 2, 2);
  config.viewports = {
      ViewportConfig{"default", {ProcessorConfig{"opengl", {{"slices", "9"}}, "test.cfg", 4}}}};
  try {
    Environment env(config, "default");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "test.cfg:4: opengl.slices: unknown parameter (opengl takes no parameters)");
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, OpenGLProcessorMethod, ::testing::Values("raycast", "slicing"));

}  // namespace
}  // namespace aura
