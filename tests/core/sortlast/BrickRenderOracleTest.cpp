// The in-process sort-last oracle: every rank crops its own copy of the scene
// (CropSceneToBrick), renders it with the real OpenGL processor, and the
// rank images composited back to front (BackToFront) must give the image of
// the whole volume. Also the unit tests of the cropping itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>
#include <string>
#include <vector>

#include "aura/Camera.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Transform.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/RenderTarget.h"
#include "core/cluster/SceneCodec.h"
#include "core/sortlast/BrickCrop.h"
#include "core/sortlast/VisibilityOrder.h"
#include "support/TestSupport.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

// 40 x 36 x 28 voxels of (1, 1.2, 1.5) mm: physically 40 x 43.2 x 42 mm.
const glm::uvec3 kGrid(40, 36, 28);
const glm::vec3 kSpacing(1.0f, 1.2f, 1.5f);
const Box kBox(-0.463f, -0.5f, -0.486f, 0.463f, 0.5f, 0.486f);  // the mm, scaled by 1 / 43.2
constexpr unsigned kSlices = 80;  // <Renderer slices>: samples across the box diagonal
const SamplingSettings kSampling{1.0f, kSlices};
constexpr unsigned kWidth = 112, kHeight = 96;

// Smooth structures: two blobs, a tilted shell and a gentle background wave.
std::shared_ptr<Texture> volumeTexture() {
  auto texture = std::make_shared<Texture>(Texture::Format::R16, kGrid.x, kGrid.y, kGrid.z);
  texture->SetSpacing(kSpacing);
  for (unsigned z = 0; z < kGrid.z; ++z)
    for (unsigned y = 0; y < kGrid.y; ++y)
      for (unsigned x = 0; x < kGrid.x; ++x) {
        const glm::vec3 p = (glm::vec3(x, y, z) + 0.5f) / glm::vec3(kGrid);
        const float blob1 =
            std::exp(-glm::dot(p - glm::vec3(0.35f, 0.4f, 0.6f), p - glm::vec3(0.35f, 0.4f, 0.6f)) / 0.02f);
        const float blob2 =
            std::exp(-glm::dot(p - glm::vec3(0.7f, 0.65f, 0.3f), p - glm::vec3(0.7f, 0.65f, 0.3f)) / 0.012f);
        const float r = glm::length((p - 0.5f) * glm::vec3(1.0f, 1.3f, 0.9f));
        const float shell = std::exp(-(r - 0.38f) * (r - 0.38f) / 0.002f);
        const float wave = 0.12f * std::sin(7.0f * p.x + 2.0f * p.z) * std::cos(5.0f * p.y);
        texture->Pixel(Color(std::clamp(0.2f + 0.55f * blob1 + 0.5f * blob2 + 0.4f * shell + wave, 0.0f, 1.0f)), x, y,
                       z);
      }
  return texture;
}

std::shared_ptr<TransferFunction> transfer() {
  return std::make_shared<TransferFunction>(std::vector<TransferFunction::Point>{{0.0f, {0.0f, 0.0f, 0.0f, 0.0f}},
                                                                                 {0.25f, {0.2f, 0.3f, 0.9f, 0.02f}},
                                                                                 {0.45f, {1.0f, 0.5f, 0.1f, 0.12f}},
                                                                                 {0.6f, {0.3f, 0.9f, 0.3f, 0.35f}},
                                                                                 {0.8f, {1.0f, 1.0f, 0.8f, 0.7f}},
                                                                                 {1.0f, {1.0f, 1.0f, 1.0f, 0.9f}}},
                                            true);
}

// Placed by a rotation and a translation, so object and world axes differ.
glm::mat4 model() {
  return glm::rotate(glm::translate(glm::mat4(1.0f), {0.04f, -0.03f, 0.02f}), 0.4f, glm::vec3(0.0f, 1.0f, 0.0f));
}

struct View {
  const char* name;
  glm::vec3 eye;  // object space of the volume
  float fovy;     // 0: orthographic
};

const View kViews[] = {
    {"axis", {0.0f, 0.0f, 2.6f}, 0.6f},
    {"oblique", {1.5f, 1.0f, 1.9f}, 0.6f},
    // Just outside the volume on the diagonal through its centre, where the
    // bricks of 4 and 8 ranks all meet: rays cross several split planes.
    {"centre", {0.56f, 0.62f, 0.6f}, 1.5f},
    // Just outside, on a diagonal through the corner of the brick grid on
    // the +x face where 3 ranks' bricks meet (y = -1/6 at voxel 12 of 36,
    // z = 0 at voxel 14 of 28): the thin brick is nearer along rays than its
    // centre says, so the centroid order fails here.
    {"corner", {0.579f, -0.042f, 0.1215f}, 1.5f},
    {"orthographic", {-1.2f, 1.6f, -1.4f}, 0.0f},
};

std::shared_ptr<Camera> camera(const View& view) {
  auto c = std::make_shared<Camera>("camera");
  const glm::mat4 m = model();
  c->LookAt(glm::vec3(m * glm::vec4(view.eye, 1.0f)), glm::vec3(m * glm::vec4(0, 0, 0, 1)), {0, 1, 0});
  if (view.fovy > 0.0f)
    c->SetPerspective(view.fovy, 0.02f, 10.0f);
  else
    c->SetOrthographic(1.8f, 0.02f, 10.0f);
  return c;
}

struct Volume {
  std::shared_ptr<Texture> texture = volumeTexture();
  std::shared_ptr<TransferFunction> tf = transfer();
};

// A fresh scene (its own geometry, appearance and cube) over the shared texture.
std::unique_ptr<Scene> makeScene(const Volume& volume, const View& view) {
  auto scene = std::make_unique<Scene>();
  scene->SetCamera(camera(view));
  auto transform = std::make_shared<Transform>("placement");
  transform->SetMatrix(model());
  auto geometry = std::make_shared<Geometry>("volume");
  geometry->AddShape(std::make_shared<VolumeCube>(kBox));
  geometry->SetAppearance(std::make_shared<Appearance>());
  geometry->GetAppearance()->AddTexture(volume.texture);
  geometry->GetAppearance()->SetTransferFunction(volume.tf);
  transform->AddChild(geometry);
  scene->AddGraph(transform);
  return scene;
}

// Premultiplied "over", back to front, each step stored in the image format
// as a compositor that keeps its buffer in that format does.
Image composite(const std::vector<Image>& images, const std::vector<unsigned>& backToFront) {
  Image out(images.front().GetFormat(), images.front().Width(), images.front().Height());
  for (unsigned rank : backToFront)
    for (unsigned y = 0; y < out.Height(); ++y)
      for (unsigned x = 0; x < out.Width(); ++x) {
        const Color front = images[rank].At(x, y);
        out.Set(x, y, front + out.At(x, y) * (1.0f - front.a));
      }
  return out;
}

double alphaSum(const Image& image) {
  double sum = 0.0;
  for (unsigned y = 0; y < image.Height(); ++y)
    for (unsigned x = 0; x < image.Width(); ++x) sum += image.At(x, y).a;
  return sum;
}

struct RankImages {
  std::vector<Image> images;
  std::vector<CroppedVolume> volumes;  // one per rank (one volume in the scene)
};

RankImages renderRanks(Environment& env, const Volume& volume, const View& view, unsigned n) {
  RankImages out;
  for (unsigned rank = 0; rank < n; ++rank) {
    auto scene = makeScene(volume, view);
    std::vector<CroppedVolume> cropped = CropSceneToBrick(*scene, rank, n, kSampling);
    EXPECT_EQ(cropped.size(), 1u);
    out.volumes.push_back(cropped.front());
    out.images.push_back(test::Render(env, *scene));
  }
  return out;
}

std::vector<unsigned> order(const RankImages& ranks, const View& view, Order kind) {
  const CroppedVolume& v = ranks.volumes.front();
  return BackToFront(v.tree, v.gridBox, v.world, *camera(view), kind);
}

const unsigned kRankCounts[] = {1, 2, 3, 4, 5, 8};

void printDiff(const char* what, const std::string& format, const View& view, unsigned n, const test::ImageDiff& d) {
  std::printf("%s %-7s %-12s n=%u: max %.3g (%.2f/255) mean %.3g (%.3f/255)\n", what, format.c_str(), view.name, n,
              d.max, d.max * 255, d.mean, d.mean * 255);
}

// The whole volume rendered by one rank, uncropped.
Image renderWhole(Environment& env, const Volume& volume, const View& view) {
  auto scene = makeScene(volume, view);
  return test::Render(env, *scene);
}

// The rank images composited in bsp order, checked for each rank contributing.
Image sortLast(Environment& env, const Volume& volume, const View& view, unsigned n, const Image& reference) {
  const RankImages ranks = renderRanks(env, volume, view, n);
  // Every brick contributes, or the comparison proves little.
  for (unsigned r = 0; r < n; ++r) EXPECT_GT(alphaSum(ranks.images[r]), 0.01 * alphaSum(reference)) << "rank " << r;
  return composite(ranks.images, order(ranks, view, Order::Bsp));
}

// Every oracle runs for both methods, at kSlices samples across the diagonal.
struct BrickRenderOracle : ::testing::TestWithParam<std::string> {
  Config config(const std::string& format) const {
    Config c = test::RenderConfig(format, kWidth, kHeight, GetParam());
    c.renderer.slices = kSlices;
    return c;
  }
};

TEST_P(BrickRenderOracle, bspCompositeOfCroppedBricksEqualsTheWholeRenderInRgba32f) {
  Environment env(config("rgba32f"), "default");
  const Volume volume;
  test::ImageDiff worst;
  for (const View& view : kViews) {
    const Image reference = renderWhole(env, volume, view);
    ASSERT_GT(alphaSum(reference), 0.05 * kWidth * kHeight) << view.name << ": the volume must fill much of the image";
    for (unsigned n : kRankCounts) {
      SCOPED_TRACE(std::string(view.name) + " n=" + std::to_string(n));
      const test::ImageDiff diff = test::Compare(sortLast(env, volume, view, n, reference), reference);
      printDiff("oracle", "rgba32f", view, n, diff);
      worst.max = std::max(worst.max, diff.max);
      worst.mean = std::max(worst.mean, diff.mean);
      if (n == 1) {
        EXPECT_EQ(diff.max, 0.0) << "one rank's crop is the whole volume";
      }
      EXPECT_LE(diff.max, 1e-4);
    }
  }
  std::printf("oracle rgba32f worst: max %.3g, mean %.3g\n", worst.max, worst.mean);
}

// rgba8 rounds every slice's contribution to 1/255 (docs/rendering.md), in
// the whole render and in each brick's differently, so the composite and the
// whole rgba8 render drift apart by far more than 3/255 here (up to 16/255,
// see docs/sortlast.md). Both drift from the exact image by about as much,
// though: sort-last adds at most 3/255 to the error rgba8 already has.
// rgba8 renders in float and rounds once at read-back (GLRenderTarget), so
// the only 8-bit rounding left is the compositing's: n images, n - 1 blends.
TEST_P(BrickRenderOracle, bspCompositeInRgba8MatchesTheWholeRender) {
  const Volume volume;
  std::vector<Image> exact;  // the rgba32f whole render, rounded to 8 bits
  {
    Environment env(config("rgba32f"), "default");
    for (const View& view : kViews) {
      const Image image = renderWhole(env, volume, view);
      Image rounded(Image::Format::RGBA8, image.Width(), image.Height());
      for (unsigned y = 0; y < image.Height(); ++y)
        for (unsigned x = 0; x < image.Width(); ++x) rounded.Set(x, y, image.At(x, y));
      exact.push_back(std::move(rounded));
    }
  }
  Environment env(config("rgba8"), "default");
  test::ImageDiff worst;
  for (std::size_t v = 0; v < std::size(kViews); ++v) {
    const View& view = kViews[v];
    const Image whole = renderWhole(env, volume, view);
    const test::ImageDiff wholeError = test::Compare(whole, exact[v]);
    printDiff("rgba8 whole vs exact", "rgba8", view, 1, wholeError);
    EXPECT_LE(wholeError.max, 1.0 / 255) << view.name << ": rgba8 is the float render rounded once";
    for (unsigned n : kRankCounts) {
      SCOPED_TRACE(std::string(view.name) + " n=" + std::to_string(n));
      const Image result = sortLast(env, volume, view, n, whole);
      const test::ImageDiff diff = test::Compare(result, whole);
      printDiff("oracle", "rgba8", view, n, diff);
      worst.max = std::max(worst.max, diff.max);
      worst.mean = std::max(worst.mean, diff.mean);
      if (n == 1) {
        EXPECT_EQ(diff.max, 0.0) << "one rank's crop is the whole volume";
      }
      // n roundings of half a step, each later one scaling the earlier ones
      // by 1 - alpha: 3 steps (SortLastOracle.cpp).
      EXPECT_LE(diff.max, 3.0 / 255);
      EXPECT_LE(diff.mean, 0.5 / 255);
    }
  }
  std::printf("oracle rgba8 worst against the whole rgba8 render: max %.3g (%.1f/255), mean %.3g (%.3f/255)\n",
              worst.max, worst.max * 255, worst.mean, worst.mean * 255);
}

// The thesis' centroid order at the corner view: for the unequal bricks of
// 3 and 5 ranks it differs from the bsp order and the composite is visibly
// wrong.
TEST_P(BrickRenderOracle, centroidOrderCompositesWronglyAtTheCornerView) {
  Environment env(config("rgba32f"), "default");
  const Volume volume;
  const View& view = kViews[3];
  const Image reference = renderWhole(env, volume, view);
  for (unsigned n : kRankCounts) {
    SCOPED_TRACE("n=" + std::to_string(n));
    const RankImages ranks = renderRanks(env, volume, view, n);
    const auto bsp = order(ranks, view, Order::Bsp);
    const auto centroid = order(ranks, view, Order::Centroid);
    const test::ImageDiff right = test::Compare(composite(ranks.images, bsp), reference);
    const test::ImageDiff wrong = test::Compare(composite(ranks.images, centroid), reference);
    std::printf("corner n=%u: centroid order %s bsp, its composite max %.3g mean %.3g (bsp max %.3g)\n", n,
                centroid == bsp ? "==" : "!=", wrong.max, wrong.mean, right.max);
    EXPECT_LE(right.max, 1e-4);
    if (n == 3 || n == 5) {
      EXPECT_NE(centroid, bsp);
      EXPECT_GT(wrong.max, 0.05);
    } else {
      // Equal bricks (n = 1, 2, 4, 8 here): where the orders differ, they
      // differ only between bricks that no pixel sees both of.
      EXPECT_LE(wrong.max, 1e-4);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, BrickRenderOracle, ::testing::Values("raycast", "slicing"));

// ---------------------------------------------------------------------------
// Cropping

VolumeCube wholeCube() { return VolumeCube(kBox); }

TEST(BrickRenderOracleCrop, brickBoxesTileTheWholeBoxWithSharedFloatFaces) {
  const VolumeCube whole = wholeCube();
  const KdTree tree = Decompose(kGrid, kSpacing, 5);
  std::vector<BrickView> views;
  for (const Brick& b : tree.Bricks()) views.push_back(ViewOfBrick(whole, kGrid, b));
  double volumeSum = 0.0;
  for (unsigned r = 0; r < 5; ++r) {
    const Brick& b = tree.BrickOf(r);
    const Box& box = views[r].box;
    volumeSum += double(box.Size().x) * box.Size().y * box.Size().z;
    for (unsigned a = 0; a < 3; ++a) {
      // Outer faces are the whole box's own floats.
      if (b.lo[a] == 0) {
        EXPECT_EQ(box.min[a], kBox.min[a]);
      }
      if (b.hi[a] == kGrid[a]) {
        EXPECT_EQ(box.max[a], kBox.max[a]);
      }
      EXPECT_NEAR(box.min[a], kBox.min[a] + float(b.lo[a]) / kGrid[a] * kBox.Size()[a], 1e-6);
    }
    // A neighbour across a face starts at exactly the float where this one ends.
    for (unsigned s = 0; s < 5; ++s)
      for (unsigned a = 0; a < 3; ++a)
        if (tree.BrickOf(s).lo[a] == b.hi[a]) {
          EXPECT_EQ(views[s].box.min[a], box.max[a]);
        }
  }
  EXPECT_NEAR(volumeSum, double(kBox.Size().x) * kBox.Size().y * kBox.Size().z, 1e-6);
}

TEST(BrickRenderOracleCrop, ghostVoxelsOnInnerFacesAndTextureBoxKeepsVoxelCoordinates) {
  const VolumeCube whole = wholeCube();
  const Brick brick{0, {13, 0, 7}, {27, 36, 28}};
  const BrickView v = ViewOfBrick(whole, kGrid, brick);
  EXPECT_EQ(v.cropLo, glm::uvec3(12, 0, 6));
  EXPECT_EQ(v.cropHi, glm::uvec3(28, 36, 28));
  // Box corners map to the brick's voxel boundaries inside the cropped texture.
  for (unsigned a = 0; a < 3; ++a) {
    const float size = float(v.cropHi[a] - v.cropLo[a]);
    EXPECT_NEAR(v.textureBox.min[a] * size + v.cropLo[a], brick.lo[a], 1e-4) << "axis " << a;
    EXPECT_NEAR(v.textureBox.max[a] * size + v.cropLo[a], brick.hi[a], 1e-4) << "axis " << a;
  }
  // A whole-volume brick is the whole cube.
  const BrickView all = ViewOfBrick(whole, kGrid, Brick{0, {0, 0, 0}, kGrid});
  EXPECT_EQ(all.box, kBox);
  EXPECT_EQ(all.textureBox, Box(0, 0, 0, 1, 1, 1));
  EXPECT_EQ(all.cropHi, kGrid);
}

TEST(BrickRenderOracleCrop, generalTextureBoxClampsBricksToTheDrawnPart) {
  // The whole cube draws texture x in [0.25, 0.75]: voxels 10 to 30 of 40.
  VolumeCube whole = wholeCube();
  whole.SetTextureBox(Box(0.25f, 0.0f, 0.0f, 0.75f, 1.0f, 1.0f));
  const Box grid = GridBox(whole);
  EXPECT_NEAR(grid.min.x, kBox.min.x - 0.5f * kBox.Size().x, 1e-6);
  EXPECT_NEAR(grid.max.x, kBox.max.x + 0.5f * kBox.Size().x, 1e-6);
  const BrickView left = ViewOfBrick(whole, kGrid, Brick{0, {0, 0, 0}, {20, 36, 28}});
  const BrickView right = ViewOfBrick(whole, kGrid, Brick{1, {20, 0, 0}, {40, 36, 28}});
  EXPECT_EQ(left.box.min.x, kBox.min.x);
  EXPECT_EQ(right.box.max.x, kBox.max.x);
  EXPECT_EQ(left.box.max.x, right.box.min.x);
  EXPECT_NEAR(left.box.max.x, 0.5f * (kBox.min.x + kBox.max.x), 1e-6);
  // Object x at the whole box's min is voxel 10: in the left crop [0, 21) that is 10/21.
  EXPECT_NEAR(left.textureBox.min.x, 10.0f / 21.0f, 1e-6);
  EXPECT_NEAR(right.textureBox.min.x, 1.0f / 21.0f, 1e-6);   // voxel 20 in the crop [19, 40)
  EXPECT_NEAR(right.textureBox.max.x, 11.0f / 21.0f, 1e-6);  // voxel 30
  // A reversed texture box mirrors the grid.
  whole.SetTextureBox(Box(1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 1.0f));
  const BrickView mirrored = ViewOfBrick(whole, kGrid, Brick{0, {0, 0, 0}, {10, 36, 28}});
  EXPECT_NEAR(mirrored.box.min.x, kBox.max.x - 0.25f * kBox.Size().x, 1e-6);
  EXPECT_EQ(mirrored.box.max.x, kBox.max.x);
  EXPECT_NEAR(mirrored.textureBox.min.x, 10.0f / 11.0f, 1e-6);  // voxel 10 of the crop [0, 11)
  EXPECT_NEAR(mirrored.textureBox.max.x, 0.0f, 1e-6);
}

TEST(BrickRenderOracleCrop, cropCopiesTheBrickVoxelsWithGhostsAndKeepsTheTextureId) {
  const auto texture = volumeTexture();
  const BrickView v = ViewOfBrick(wholeCube(), kGrid, Brick{2, {20, 12, 0}, {40, 36, 14}});
  const auto cropped = CropToBrick(*texture, v);
  EXPECT_EQ(cropped->Size(), glm::uvec3(21, 25, 15));
  EXPECT_EQ(cropped->Id(), texture->Id());
  EXPECT_EQ(cropped->Spacing(), kSpacing);
  for (unsigned z = 0; z < 15; z += 7)
    for (unsigned y = 0; y < 25; y += 6)
      for (unsigned x = 0; x < 21; x += 5) EXPECT_EQ(cropped->Pixel(x, y, z), texture->Pixel(19 + x, 11 + y, z));
}

TEST(BrickRenderOracleCrop, cropSceneToBrickSetsBoxTextureAndKeepsWorldDistances) {
  const Volume volume;
  auto scene = makeScene(volume, kViews[0]);
  auto& geometry = static_cast<Geometry&>(*static_cast<Graph&>(*scene->Children()[0]).Children()[0]);
  const VolumeCube original = static_cast<const VolumeCube&>(*geometry.Shapes()[0]);
  const auto result = CropSceneToBrick(*scene, 3, 5, kSampling);
  ASSERT_EQ(result.size(), 1u);
  const CroppedVolume& v = result[0];
  EXPECT_EQ(v.geometry, &geometry);
  EXPECT_EQ(v.world, model());
  EXPECT_EQ(v.gridBox, kBox);
  EXPECT_EQ(v.brick, Decompose(kGrid, kSpacing, 5).BrickOf(3));
  const auto* cube = dynamic_cast<const BrickVolumeCube*>(geometry.Shapes()[0].get());
  ASSERT_NE(cube, nullptr);
  EXPECT_EQ(cube->GetBox(), v.view.box);
  EXPECT_EQ(cube->TextureBox(), v.view.textureBox);
  // The whole's sampling, explicit: every brick samples as the whole volume.
  EXPECT_EQ(cube->SampleDistance(), SampleDistanceOf(original, kGrid, kSampling));
  EXPECT_FLOAT_EQ(cube->SampleDistance(), glm::length(kBox.Size()) / float(kSlices));
  EXPECT_EQ(cube->VoxelSpacing(), VoxelSpacingOf(original, kGrid));
  EXPECT_EQ(cube->Whole().GetBox(), kBox);
  EXPECT_EQ(cube->Whole().SampleDistance(), 0.0f);
  // Ghost voxels: 2 (filtering, gradients) + ceil(sample distance / voxel spacing) for the segment end.
  const unsigned ghost = GhostVoxels(original, kGrid, kSampling);
  EXPECT_EQ(ghost, 2u + unsigned(std::ceil(cube->SampleDistance() / cube->VoxelSpacing())));
  for (unsigned a = 0; a < 3; ++a) {
    if (v.brick.lo[a] > 0) {
      EXPECT_EQ(v.view.cropLo[a], v.brick.lo[a] > ghost ? v.brick.lo[a] - ghost : 0u) << "axis " << a;
    }
    if (v.brick.hi[a] < kGrid[a]) {
      EXPECT_EQ(v.view.cropHi[a], std::min(kGrid[a], v.brick.hi[a] + ghost)) << "axis " << a;
    }
  }
  const auto& texture = geometry.GetAppearance()->Textures()[0];
  EXPECT_EQ(texture->Size(), v.view.cropHi - v.view.cropLo);
  EXPECT_EQ(texture->Id(), volume.texture->Id());
  EXPECT_EQ(volume.texture->Size(), kGrid);  // the whole texture itself is untouched
}

TEST(BrickRenderOracleCrop, croppingAgainLeavesACroppedSceneAsItIs) {
  const Volume volume;
  auto scene = makeScene(volume, kViews[0]);
  auto& geometry = static_cast<Geometry&>(*static_cast<Graph&>(*scene->Children()[0]).Children()[0]);
  const auto first = CropSceneToBrick(*scene, 1, 4, kSampling);
  const auto shape = geometry.Shapes()[0];
  const auto texture = geometry.GetAppearance()->Textures()[0];
  const auto second = CropSceneToBrick(*scene, 1, 4, kSampling);
  EXPECT_EQ(geometry.Shapes()[0], shape);
  EXPECT_EQ(geometry.GetAppearance()->Textures()[0], texture);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].brick, first[0].brick);
  EXPECT_EQ(second[0].view.box, first[0].view.box);
  EXPECT_EQ(second[0].view.cropLo, first[0].view.cropLo);
  EXPECT_EQ(second[0].gridBox, kBox);
  EXPECT_EQ(second[0].tree.Ranks(), 4u);
}

TEST(BrickRenderOracleCrop, aNewWholeTextureInPlaceOfTheCropIsCroppedAgain) {
  const Volume volume;
  auto scene = makeScene(volume, kViews[0]);
  auto& geometry = static_cast<Geometry&>(*static_cast<Graph&>(*scene->Children()[0]).Children()[0]);
  const auto first = CropSceneToBrick(*scene, 2, 3, kSampling);
  // A new revision arrives: a whole texture with other voxels, same id.
  auto revised = std::make_shared<Texture>(Texture::Format::R16, kGrid.x, kGrid.y, kGrid.z);
  revised->AssignId(volume.texture->Id());
  revised->SetSpacing(kSpacing);
  for (unsigned z = 0; z < kGrid.z; ++z)
    for (unsigned y = 0; y < kGrid.y; ++y)
      for (unsigned x = 0; x < kGrid.x; ++x) revised->Pixel(Color(float(x + y + z) / 128.0f), x, y, z);
  geometry.GetAppearance()->SetTexture(0, revised);
  const auto second = CropSceneToBrick(*scene, 2, 3, kSampling);
  ASSERT_EQ(second.size(), 1u);
  const auto& texture = geometry.GetAppearance()->Textures()[0];
  EXPECT_EQ(texture->Size(), first[0].view.cropHi - first[0].view.cropLo);
  const glm::uvec3 lo = second[0].view.cropLo;
  EXPECT_EQ(texture->Pixel(3, 4, 5), revised->Pixel(lo.x + 3, lo.y + 4, lo.z + 5));
  // The box comes from the remembered whole cube, not from the brick's box.
  EXPECT_EQ(geometry.Shapes()[0]->GetKind(), Shape::Kind::VolumeCube);
  EXPECT_EQ(static_cast<const VolumeCube&>(*geometry.Shapes()[0]).GetBox(), first[0].view.box);
}

TEST(BrickRenderOracleCrop, replicaGeometryUpdateIsCroppedAgain) {
  // The master's scene crosses the wire; the slave crops its replica, the
  // master then changes the cube and the replica rebuilds the shape whole.
  const Volume volume;
  auto master = makeScene(volume, kViews[0]);
  Scene slave;
  SceneEncoder encoder;
  SceneReplica replica(slave);
  replica.Apply(encoder.Encode(*master));
  const auto first = CropSceneToBrick(slave, 0, 2, kSampling);
  ASSERT_EQ(first.size(), 1u);
  auto& masterGeometry = static_cast<Geometry&>(*static_cast<Graph&>(*master->Children()[0]).Children()[0]);
  auto cube = std::make_shared<VolumeCube>(kBox);
  cube->SetSampleDistance(0.005f);
  masterGeometry.ClearShapes();
  masterGeometry.AddShape(cube);
  replica.Apply(encoder.Encode(*master));
  const auto second = CropSceneToBrick(slave, 0, 2, kSampling);
  ASSERT_EQ(second.size(), 1u);
  const auto& shape = static_cast<const VolumeCube&>(*second[0].geometry->Shapes()[0]);
  EXPECT_EQ(shape.GetBox(), first[0].view.box);
  EXPECT_EQ(shape.SampleDistance(), 0.005f);
  EXPECT_EQ(second[0].geometry->GetAppearance()->Textures()[0]->Size(), first[0].view.cropHi - first[0].view.cropLo);
}

TEST(BrickRenderOracleCrop, misuseIsAUsageErrorWithAnExactMessage) {
  const Volume volume;
  auto scene = makeScene(volume, kViews[0]);
  EXPECT_EQ(test::UsageErrorOf([&] { CropSceneToBrick(*scene, 4, 4, kSampling); }),
            "aura::CropSceneToBrick(): rank 4 is not below the world size 4");
  auto& geometry = static_cast<Geometry&>(*static_cast<Graph&>(*scene->Children()[0]).Children()[0]);
  CropSceneToBrick(*scene, 1, 4, kSampling);
  EXPECT_EQ(test::UsageErrorOf([&] { CropSceneToBrick(*scene, 2, 4, kSampling); }), "aura::CropSceneToBrick(): geometry 'volume' (id " +
                                                                     std::to_string(geometry.Id()) +
                                                                     ") is cropped for rank 1 of 4, not rank 2 of 4");
  geometry.AddShape(std::make_shared<VolumeCube>(kBox));
  EXPECT_EQ(test::UsageErrorOf([&] { CropSceneToBrick(*scene, 1, 4, kSampling); }),
            "aura::CropSceneToBrick(): geometry 'volume' (id " + std::to_string(geometry.Id()) +
                ") has several volume cubes; sort-last crops one per geometry");
  // More ranks than the decomposition can serve.
  auto tiny = std::make_unique<Scene>();
  auto g = std::make_shared<Geometry>("tiny");
  g->AddShape(std::make_shared<VolumeCube>(kBox));
  g->SetAppearance(std::make_shared<Appearance>());
  g->GetAppearance()->AddTexture(std::make_shared<Texture>(Texture::Format::R8, 2, 1, 1));
  tiny->AddGraph(g);
  EXPECT_EQ(test::UsageErrorOf([&] { CropSceneToBrick(*tiny, 0, 3, kSampling); }),
            "aura::Decompose(): cannot split 2x1x1 voxels into 3 bricks (a 1x1x1 brick would go to 2 ranks)");
}

TEST(BrickRenderOracleCrop, scenesWithoutVolumesAreLeftAlone) {
  Scene scene;
  auto g = std::make_shared<Geometry>("mesh");
  g->AddShape(std::make_shared<Mesh>(Mesh::MakeBox(kBox)));
  scene.AddGraph(g);
  auto flat = std::make_shared<Geometry>("flat");
  flat->AddShape(std::make_shared<VolumeCube>(kBox));
  flat->SetAppearance(std::make_shared<Appearance>());
  flat->GetAppearance()->AddTexture(std::make_shared<Texture>(Texture::Format::R8, 4, 4));  // 2D
  scene.AddGraph(flat);
  EXPECT_TRUE(CropSceneToBrick(scene, 0, 2, kSampling).empty());
  EXPECT_EQ(flat->GetAppearance()->Textures()[0]->SizeY(), 4u);
  EXPECT_EQ(dynamic_cast<const BrickVolumeCube*>(flat->Shapes()[0].get()), nullptr);
}

}  // namespace
}  // namespace aura
