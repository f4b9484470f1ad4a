#include "core/gl/BlockGrid.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "core/scene/Sampling.h"

namespace aura {
namespace {

// The normalized value the GL texture holds at texel i (its red channel).
template <class T>
float normalized(const std::byte* data, std::size_t i, std::size_t stride, float scale) {
  T v;
  std::memcpy(&v, data + i * stride, sizeof v);
  return float(v) * scale;
}

// best[i] = min(best[i], min over the j before i in one direction of
// max(distance, line[j])), in one sweep. `sources` holds the j that may
// still be nearest: a later j with a value no higher hides an earlier one
// for good, so values rise from front to back; and once the front costs no
// less than the one behind it, it never does again (its cost starts rising
// with the distance first), and then the front is the least of them all.
template <bool kBackward>
void sweep(const std::vector<unsigned>& line, std::vector<unsigned>& best, std::vector<unsigned>& sources) {
  const unsigned n = unsigned(line.size());
  const auto at = [n](unsigned p) { return kBackward ? n - 1 - p : p; };
  const auto cost = [&](unsigned source, unsigned p) { return std::max(p - source, line[at(source)]); };
  sources.clear();
  std::size_t front = 0;
  for (unsigned p = 0; p < n; ++p) {
    while (sources.size() > front && line[at(sources.back())] >= line[at(p)]) sources.pop_back();
    sources.push_back(p);
    while (sources.size() - front >= 2 && cost(sources[front], p) >= cost(sources[front + 1], p)) ++front;
    best[at(p)] = std::min(best[at(p)], cost(sources[front], p));
  }
}

// One pass of the separable Chebyshev distance transform along the axis
// with `stride` and `count` blocks: d(i) = min over j of max(|i - j|, d(j)),
// capped at 255, in linear time. Along the first axis d is 0 (may show) or
// 255 (clear).
void chebyshevPass(std::vector<std::uint8_t>& d, const glm::uvec3& size, unsigned axis) {
  const std::size_t strides[3] = {1, size.x, std::size_t(size.x) * size.y};
  const std::size_t stride = strides[axis];
  const unsigned count = size[int(axis)];
  std::vector<unsigned> line(count), best(count), sources;
  sources.reserve(count);
  // Each line of the axis once: from each block whose coordinate on it is 0.
  for (std::size_t outer = 0; outer < d.size(); outer += stride * count)
    for (std::size_t start = outer; start < outer + stride; ++start) {
      for (unsigned i = 0; i < count; ++i) line[i] = d[start + i * stride];
      best = line;
      sweep<false>(line, best, sources);
      sweep<true>(line, best, sources);
      for (unsigned i = 0; i < count; ++i) d[start + i * stride] = std::uint8_t(best[i]);
    }
}

}  // namespace

BlockGrid::BlockGrid(const Texture& texture) : BlockGrid(texture, SkipBlockSide(texture.Size())) {}

BlockGrid::BlockGrid(const Texture& texture, unsigned side) : side_(side) {
  AURA_ASSERT(texture.Dimension() == 3, "aura::BlockGrid: needs a 3D texture");
  AURA_ASSERT(side > 0, "aura::BlockGrid: blocks need a side of at least one voxel");
  const glm::uvec3 n = texture.Size();
  size_ = (n + side - 1u) / side;
  const std::byte* data = texture.Data().data();
  const std::size_t stride = texture.BytesPerPixel();
  float (*read)(const std::byte*, std::size_t, std::size_t, float) = nullptr;
  float scale = 1.0f;
  switch (texture.GetFormat()) {
    case Texture::Format::R8:
    case Texture::Format::RGBA8:
      read = normalized<std::uint8_t>;
      scale = 1.0f / 255.0f;
      break;
    case Texture::Format::R16:
      read = normalized<std::uint16_t>;
      scale = 1.0f / 65535.0f;
      break;
    case Texture::Format::R32F:
    case Texture::Format::RGBA32F:
      read = normalized<float>;
      break;
  }
  // Per x-row of each block layer first, then per block: one pass over the data.
  ranges_.assign(std::size_t(size_.x) * size_.y * size_.z, glm::vec2(INFINITY, -INFINITY));
  for (unsigned z = 0; z < n.z; ++z) {
    for (unsigned y = 0; y < n.y; ++y) {
      const std::size_t row = (std::size_t(z) * n.y + y) * n.x;
      for (unsigned bx = 0; bx < size_.x; ++bx) {
        // The row's voxels that filtering in block bx can read.
        const unsigned x0 = bx * side > 0 ? bx * side - 1 : 0;
        const unsigned x1 = std::min(n.x, (bx + 1) * side + 1);
        glm::vec2 r(INFINITY, -INFINITY);
        for (unsigned x = x0; x < x1; ++x) {
          const float v = read(data, row + x, stride, scale);
          r = glm::vec2(std::min(r.x, v), std::max(r.y, v));
        }
        // This voxel row feeds the blocks whose apron-grown extent holds y and z.
        const unsigned by0 = y > 0 ? (y - 1) / side : 0, by1 = std::min(size_.y - 1, (y + 1) / side);
        const unsigned bz0 = z > 0 ? (z - 1) / side : 0, bz1 = std::min(size_.z - 1, (z + 1) / side);
        for (unsigned bz = bz0; bz <= bz1; ++bz)
          for (unsigned by = by0; by <= by1; ++by) {
            glm::vec2& b = ranges_[(std::size_t(bz) * size_.y + by) * size_.x + bx];
            b = glm::vec2(std::min(b.x, r.x), std::max(b.y, r.y));
          }
      }
    }
  }
}

std::vector<std::uint8_t> BlockGrid::Classify(const std::vector<float>& alphas) const {
  AURA_ASSERT(alphas.size() >= 2, "aura::BlockGrid::Classify(): need a table of at least 2 entries");
  const long last = long(alphas.size()) - 1;
  std::vector<unsigned> opaque(alphas.size() + 1, 0);  // prefix counts of entries with alpha > 0
  for (std::size_t i = 0; i < alphas.size(); ++i) opaque[i + 1] = opaque[i] + (alphas[i] > 0.0f ? 1 : 0);
  std::vector<std::uint8_t> radius(ranges_.size());
  for (std::size_t i = 0; i < ranges_.size(); ++i) {
    const glm::vec2 r = glm::clamp(ranges_[i], 0.0f, 1.0f);
    const long lo = std::clamp(long(std::floor(r.x * float(last))) - 1, 0L, last);
    const long hi = std::clamp(long(std::ceil(r.y * float(last))) + 1, 0L, last);
    radius[i] = opaque[std::size_t(hi) + 1] == opaque[std::size_t(lo)] ? 255 : 0;
  }
  for (unsigned axis = 0; axis < 3; ++axis) chebyshevPass(radius, size_, axis);
  return radius;
}

}  // namespace aura
