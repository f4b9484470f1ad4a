#include "core/sortlast/BrickCrop.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "core/sortlast/VoxelWork.h"

namespace aura {
namespace {

void checkWhole(const VolumeCube& whole, const char* function) {
  const Box& b = whole.GetBox();
  const Box& t = whole.TextureBox();
  AURA_ASSERT(glm::all(glm::lessThan(b.min, b.max)) && glm::all(glm::notEqual(t.min, t.max)),
              std::string(function) + ": the whole cube's Box and TextureBox need extent on every axis");
}

// Where voxel boundary i (of n) lies on axis a, clamped into the whole Box.
// Every brick computes a shared face with this one function, so neighbours
// get the same float and the half-open box test splits samples exactly; the
// outer faces are the whole Box's own floats.
float boundary(const VolumeCube& whole, unsigned a, unsigned i, unsigned n) {
  const Box& b = whole.GetBox();
  const Box& t = whole.TextureBox();
  const double s = (double(i) / double(n) - double(t.min[a])) / (double(t.max[a]) - double(t.min[a]));
  if (s <= 0.0) return b.min[a];
  if (s >= 1.0) return b.max[a];
  return float(double(b.min[a]) + s * (double(b.max[a]) - double(b.min[a])));
}

// The whole volume's voxel coordinate (0 to n) of object coordinate x on axis a.
double voxelAt(const VolumeCube& whole, unsigned a, double x, unsigned n) {
  const Box& b = whole.GetBox();
  const Box& t = whole.TextureBox();
  const double s = (x - double(b.min[a])) / (double(b.max[a]) - double(b.min[a]));
  return double(n) * (double(t.min[a]) + s * (double(t.max[a]) - double(t.min[a])));
}

VoxelWork::Unit unitOf(Balance balance) {
  return balance == Balance::Blocks ? VoxelWork::Unit::Block : VoxelWork::Unit::Voxel;
}

// Fresh cuts of `whole`: balanced for tf's work, or even without tf. Only
// cuts that can move keep the whole texture (balance off frees it).
BrickCuts cut(const std::shared_ptr<const Texture>& whole, const TransferFunction* tf, unsigned n, Balance balance) {
  if (!tf)
    return {Decompose(whole->Size(), whole->Spacing(), n), balance == Balance::Off ? nullptr : whole, std::nullopt};
  return {Decompose(VoxelWork(*whole, *tf, unitOf(balance)), whole->Spacing(), n), whole, *tf};
}

// The cuts that replace `old` under tf (null: even cuts), or none while old
// still holds: the same tf, or the predicted imbalance under the new one
// within kRebalanceAbove (then only the tf they stand for changes).
std::optional<BrickCuts> recut(const BrickCuts& old, const TransferFunction* tf, unsigned n, Balance balance) {
  if (!tf) return old.balancedFor ? std::optional(cut(old.whole, nullptr, n, balance)) : std::nullopt;
  if (old.balancedFor && *old.balancedFor == *tf) return std::nullopt;
  const VoxelWork work(*old.whole, *tf, unitOf(balance));
  if (old.balancedFor && PredictedImbalance(old.tree, work) <= kRebalanceAbove)
    return BrickCuts{old.tree, old.whole, *tf};
  return BrickCuts{Decompose(work, old.whole->Spacing(), n), old.whole, *tf};
}

std::string describe(const Geometry& g) { return "geometry '" + g.Name() + "' (id " + std::to_string(g.Id()) + ")"; }

}  // namespace

Box GridBox(const VolumeCube& whole) {
  checkWhole(whole, "aura::GridBox()");
  const Box& b = whole.GetBox();
  const Box& t = whole.TextureBox();
  Box grid;
  for (unsigned a = 0; a < 3; ++a) {
    const double scale = (double(b.max[a]) - double(b.min[a])) / (double(t.max[a]) - double(t.min[a]));
    grid.min[a] = float(double(b.min[a]) - double(t.min[a]) * scale);
    grid.max[a] = float(double(b.min[a]) + (1.0 - double(t.min[a])) * scale);
  }
  return grid;
}

BrickView ViewOfBrick(const VolumeCube& whole, glm::uvec3 textureSize, const Brick& brick, unsigned ghost) {
  checkWhole(whole, "aura::ViewOfBrick()");
  AURA_ASSERT(glm::all(glm::lessThan(brick.lo, brick.hi)) && glm::all(glm::lessThanEqual(brick.hi, textureSize)),
              "aura::ViewOfBrick(): the brick's voxels must be a non-empty part of the texture");
  BrickView v;
  for (unsigned a = 0; a < 3; ++a) {
    const unsigned n = textureSize[a];
    const float x0 = boundary(whole, a, brick.lo[a], n), x1 = boundary(whole, a, brick.hi[a], n);
    v.box.min[a] = std::min(x0, x1);
    v.box.max[a] = std::max(x0, x1);
    // Ghost voxels beyond each inner face feed the samples there; on the
    // volume's faces clamp-to-edge does what the whole texture does.
    v.cropLo[a] = brick.lo[a] > ghost ? brick.lo[a] - ghost : 0;
    v.cropHi[a] = std::min(n, brick.hi[a] + ghost);
    const double cropLo = v.cropLo[a], cropSize = double(v.cropHi[a] - v.cropLo[a]);
    v.textureBox.min[a] = float((voxelAt(whole, a, v.box.min[a], n) - cropLo) / cropSize);
    v.textureBox.max[a] = float((voxelAt(whole, a, v.box.max[a], n) - cropLo) / cropSize);
  }
  return v;
}

unsigned GhostVoxels(const VolumeCube& whole, glm::uvec3 textureSize, const SamplingSettings& settings) {
  const float reach = SampleDistanceOf(whole, textureSize, settings) / VoxelSpacingOf(whole, textureSize);
  return 2 + unsigned(std::ceil(reach));
}

std::shared_ptr<Texture> CropToBrick(const Texture& whole, const BrickView& view) {
  auto cropped = std::make_shared<Texture>(whole.Crop(view.cropLo, view.cropHi));
  // The brick stands for the master's texture: keep its id so that id-based
  // lookups (replica updates, logs) still find it.
  cropped->AssignId(whole.Id());
  return cropped;
}

BrickVolumeCube::BrickVolumeCube(const VolumeCube& whole, const BrickView& view, unsigned rank, unsigned worldSize,
                                 glm::uvec3 wholeTextureSize, const std::shared_ptr<Texture>& cropped,
                                 const SamplingSettings& settings, BrickCuts cuts)
    : VolumeCube(view.box),
      wholeBox_(whole.GetBox()),
      wholeTextureBox_(whole.TextureBox()),
      wholeSampleDistance_(whole.SampleDistance()),
      wholeVoxelSpacing_(whole.VoxelSpacing()),
      wholeTextureSize_(wholeTextureSize),
      rank_(rank),
      worldSize_(worldSize),
      cropped_(cropped),
      cuts_(std::move(cuts)) {
  SetTextureBox(view.textureBox);
  SetSampleDistance(SampleDistanceOf(whole, wholeTextureSize, settings));
  SetVoxelSpacing(VoxelSpacingOf(whole, wholeTextureSize));
}

VolumeCube BrickVolumeCube::Whole() const {
  VolumeCube whole(wholeBox_);
  whole.SetTextureBox(wholeTextureBox_);
  whole.SetSampleDistance(wholeSampleDistance_);
  whole.SetVoxelSpacing(wholeVoxelSpacing_);
  return whole;
}

bool BrickVolumeCube::IsCroppedTexture(const std::shared_ptr<Texture>& texture) const {
  return texture && cropped_.lock() == texture;
}

std::vector<CroppedVolume> CropSceneToBrick(Scene& scene, unsigned rank, unsigned worldSize,
                                            const SamplingSettings& settings, Balance balance) {
  AURA_ASSERT(rank < worldSize, "aura::CropSceneToBrick(): rank " + std::to_string(rank) +
                                    " is not below the world size " + std::to_string(worldSize));
  std::vector<CroppedVolume> volumes;
  Traverse(scene, [&](Node& node, const glm::mat4& world) {
    if (node.Type() != NodeType::Geometry) return;
    auto& geometry = static_cast<Geometry&>(node);
    const auto& appearance = geometry.GetAppearance();
    if (!appearance || appearance->Textures().empty()) return;
    const std::shared_ptr<Texture> texture = appearance->Textures().front();
    if (!texture || texture->Dimension() != 3) return;
    std::vector<std::shared_ptr<Shape>> shapes = geometry.Shapes();
    std::size_t index = shapes.size();
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      if (!shapes[i] || shapes[i]->GetKind() != Shape::Kind::VolumeCube) continue;
      AURA_ASSERT(index == shapes.size(), "aura::CropSceneToBrick(): " + describe(geometry) +
                                              " has several volume cubes; sort-last crops one per geometry");
      index = i;
    }
    if (index == shapes.size()) return;

    auto* brickCube = dynamic_cast<BrickVolumeCube*>(shapes[index].get());
    const bool cropped = brickCube && brickCube->IsCroppedTexture(texture);
    AURA_ASSERT(!cropped || (brickCube->Rank() == rank && brickCube->WorldSize() == worldSize),
                "aura::CropSceneToBrick(): " + describe(geometry) + " is cropped for rank " +
                    std::to_string(brickCube->Rank()) + " of " + std::to_string(brickCube->WorldSize()) +
                    ", not rank " + std::to_string(rank) + " of " + std::to_string(worldSize));
    // The whole volume: this cube when fresh, else the one the brick cube
    // remembers (its texture is a crop, or a new whole texture replaced it).
    const VolumeCube whole = brickCube ? brickCube->Whole() : static_cast<const VolumeCube&>(*shapes[index]);
    const TransferFunction* tf = balance != Balance::Off ? appearance->GetTransferFunction().get() : nullptr;
    // Cuts to crop with anew: a fresh volume's, or moved cuts that move this
    // rank's brick (moved cuts that keep it only update the brick cube's).
    std::optional<BrickCuts> fresh;
    if (!cropped) {
      fresh = cut(texture, tf, worldSize, balance);
    } else if (std::optional<BrickCuts> moved = recut(brickCube->Cuts(), tf, worldSize, balance)) {
      if (moved->tree.BrickOf(rank) == brickCube->Cuts().tree.BrickOf(rank)) brickCube->SetCuts(std::move(*moved));
      else fresh = std::move(moved);
    }
    const BrickCuts& cuts = fresh ? *fresh : brickCube->Cuts();
    const glm::uvec3 size = cuts.tree.Size();
    CroppedVolume volume;
    volume.geometry = &geometry;
    volume.world = world;
    volume.gridBox = GridBox(whole);
    volume.tree = cuts.tree;
    volume.brick = volume.tree.BrickOf(rank);
    volume.view = ViewOfBrick(whole, size, volume.brick, GhostVoxels(whole, size, settings));
    if (fresh) {
      // A fresh volume's texture is whole; moved cuts crop the kept whole one.
      const std::shared_ptr<Texture> crop = CropToBrick(cropped ? *fresh->whole : *texture, volume.view);
      shapes[index] = std::make_shared<BrickVolumeCube>(whole, volume.view, rank, worldSize, size, crop, settings,
                                                        std::move(*fresh));
      appearance->SetTexture(0, crop);
      geometry.ClearShapes();
      for (auto& shape : shapes) geometry.AddShape(std::move(shape));
    }
    volumes.push_back(std::move(volume));
  });
  return volumes;
}

}  // namespace aura
