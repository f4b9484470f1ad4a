#include "core/sortlast/VoxelWork.h"

#include <algorithm>
#include <cstring>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/scene/Sampling.h"

namespace aura {
namespace {

constexpr unsigned kEntries = 65536;  // R16 exactly; R8 as entry 257 x value

// The table entry of texel i (its red channel, normalized as the GL texture holds it).
template <class T>
std::size_t entryOf(const std::byte* data, std::size_t i, std::size_t stride) {
  T v;
  std::memcpy(&v, data + i * stride, sizeof v);
  if constexpr (sizeof(T) == 1) return std::size_t(v) * 257u;
  else if constexpr (sizeof(T) == 2) return v;
  else return std::size_t(std::clamp(float(v), 0.0f, 1.0f) * float(kEntries - 1) + 0.5f);
}

template <class T>
void classify(const Texture& volume, const std::vector<std::uint8_t>& opaqueEntry, std::vector<std::uint8_t>& out) {
  const std::byte* data = volume.Data().data();
  const std::size_t stride = volume.BytesPerPixel();
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = opaqueEntry[entryOf<T>(data, i, stride)];
}

}  // namespace

VoxelWork::VoxelWork(const Texture& volume, const TransferFunction& tf, Unit unit) : size_(volume.Size()) {
  AURA_ASSERT(volume.Dimension() == 3, "aura::VoxelWork: needs a 3D texture");
  const glm::vec2 range = volume.ValueRange();
  const std::vector<Color> table = tf.Table(range.x, range.y, kEntries);
  std::vector<std::uint8_t> opaqueEntry(kEntries);
  for (unsigned i = 0; i < kEntries; ++i) opaqueEntry[i] = table[i].a > 0.0f ? 1 : 0;
  opaque_.resize(std::size_t(size_.x) * size_.y * size_.z);
  switch (volume.GetFormat()) {
    case Texture::Format::R8:
    case Texture::Format::RGBA8:
      classify<std::uint8_t>(volume, opaqueEntry, opaque_);
      break;
    case Texture::Format::R16:
      classify<std::uint16_t>(volume, opaqueEntry, opaque_);
      break;
    case Texture::Format::R32F:
    case Texture::Format::RGBA32F:
      classify<float>(volume, opaqueEntry, opaque_);
      break;
  }
  if (unit == Unit::Block) spreadToBlocks();
}

void VoxelWork::spreadToBlocks() {
  const unsigned side = SkipBlockSide(size_);
  const glm::uvec3 blocks = (size_ + side - 1u) / side;
  std::vector<std::uint8_t> sampled(std::size_t(blocks.x) * blocks.y * blocks.z, 0);
  // A voxel feeds the blocks whose extent grown by one voxel holds it.
  const auto range = [side](unsigned v, unsigned count) {
    return glm::uvec2(v > 0 ? (v - 1) / side : 0, std::min(count - 1, (v + 1) / side));
  };
  for (unsigned z = 0; z < size_.z; ++z)
    for (unsigned y = 0; y < size_.y; ++y)
      for (unsigned x = 0; x < size_.x; ++x) {
        if (!opaque_[(std::size_t(z) * size_.y + y) * size_.x + x]) continue;
        const glm::uvec2 bx = range(x, blocks.x), by = range(y, blocks.y), bz = range(z, blocks.z);
        for (unsigned k = bz.x; k <= bz.y; ++k)
          for (unsigned j = by.x; j <= by.y; ++j)
            for (unsigned i = bx.x; i <= bx.y; ++i) sampled[(std::size_t(k) * blocks.y + j) * blocks.x + i] = 1;
      }
  for (unsigned z = 0; z < size_.z; ++z)
    for (unsigned y = 0; y < size_.y; ++y)
      for (unsigned x = 0; x < size_.x; ++x)
        opaque_[(std::size_t(z) * size_.y + y) * size_.x + x] =
            sampled[(std::size_t(z / side) * blocks.y + y / side) * blocks.x + x / side];
}

std::vector<std::uint64_t> VoxelWork::Layers(glm::uvec3 lo, glm::uvec3 hi, unsigned axis) const {
  AURA_ASSERT(axis < 3 && glm::all(glm::lessThan(lo, hi)) && glm::all(glm::lessThanEqual(hi, size_)),
              "aura::VoxelWork::Layers(): the box must be a non-empty part of the volume and the axis 0, 1 or 2");
  std::vector<std::uint64_t> layers(hi[axis] - lo[axis], 0);
  for (unsigned z = lo.z; z < hi.z; ++z)
    for (unsigned y = lo.y; y < hi.y; ++y) {
      const std::uint8_t* row = opaque_.data() + (std::size_t(z) * size_.y + y) * size_.x;
      if (axis == 0) {
        for (unsigned x = lo.x; x < hi.x; ++x) layers[x - lo.x] += row[x];
      } else {
        unsigned count = 0;
        for (unsigned x = lo.x; x < hi.x; ++x) count += row[x];
        layers[(axis == 1 ? y : z) - lo[axis]] += count;
      }
    }
  return layers;
}

std::uint64_t VoxelWork::In(glm::uvec3 lo, glm::uvec3 hi) const {
  const std::vector<std::uint64_t> layers = Layers(lo, hi, 2);
  std::uint64_t sum = 0;
  for (std::uint64_t l : layers) sum += l;
  return sum;
}

}  // namespace aura
