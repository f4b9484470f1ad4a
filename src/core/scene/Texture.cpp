#include "aura/Texture.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <string>

#include "aura/Error.h"
#include "aura/Fwd.h"
#include "core/base/Bytes.h"

namespace aura {
namespace {

template <class T>
T quantize(float v) {
  constexpr float kMax = float(std::numeric_limits<T>::max());
  return T(std::lround(std::clamp(v, 0.0f, 1.0f) * kMax));
}

std::atomic<std::uint64_t> nextId{1};

}  // namespace

Texture::Texture(Format format, unsigned x, unsigned y, unsigned z)
    : format_(format), x_(x), y_(y), z_(z), id_(nextId.fetch_add(1)) {
  AURA_ASSERT(x > 0, "aura::Texture::Texture(): size x must be positive");
  AURA_ASSERT(z == 0 || y > 0, "aura::Texture::Texture(): a 3D texture needs a y size");
  const auto bytes = DataSize(format, x, y, z);
  AURA_ASSERT(bytes.has_value(), "aura::Texture::Texture(): size " + std::to_string(x) + " x " + std::to_string(y) +
                                     " x " + std::to_string(z) + " at " + std::to_string(BytesPerPixel(format)) +
                                     " bytes per texel overflows");
  data_.resize(*bytes);
}

std::optional<std::size_t> Texture::DataSize(Format format, unsigned x, unsigned y, unsigned z) {
  std::size_t n = BytesPerPixel(format);
  for (std::size_t s : {x, std::max(y, 1u), std::max(z, 1u)})
    if (__builtin_mul_overflow(n, s, &n)) return std::nullopt;
  return n;
}

unsigned Texture::Dimension() const { return z_ > 0 ? 3 : (y_ > 0 ? 2 : 1); }

glm::uvec3 Texture::Size() const { return {x_, std::max(y_, 1u), std::max(z_, 1u)}; }

std::size_t Texture::BytesPerPixel(Format format) {
  switch (format) {
    case Format::R8: return 1;
    case Format::R16: return 2;
    case Format::R32F: return 4;
    case Format::RGBA8: return 4;
    case Format::RGBA32F: return 16;
  }
  return 0;
}

std::size_t Texture::BytesPerPixel() const { return BytesPerPixel(format_); }

std::size_t Texture::offset(unsigned x, unsigned y, unsigned z) const {
  const glm::uvec3 s = Size();
  AURA_ASSERT(x < s.x && y < s.y && z < s.z, "aura::Texture::Pixel(): coordinates out of range");
  return ((std::size_t(z) * s.y + y) * s.x + x) * BytesPerPixel();
}

Color Texture::Pixel(unsigned x, unsigned y, unsigned z) const {
  const std::byte* p = data_.data() + offset(x, y, z);
  switch (format_) {
    case Format::R8: {
      const float v = float(LoadAt<std::uint8_t>(p)) / 255.0f;
      return {v, v, v, 1.0f};
    }
    case Format::R16: {
      const float v = float(LoadAt<std::uint16_t>(p)) / 65535.0f;
      return {v, v, v, 1.0f};
    }
    case Format::R32F: {
      const float v = LoadAt<float>(p);
      return {v, v, v, 1.0f};
    }
    case Format::RGBA8:
      return {float(LoadAt<std::uint8_t>(p)) / 255.0f, float(LoadAt<std::uint8_t>(p + 1)) / 255.0f,
              float(LoadAt<std::uint8_t>(p + 2)) / 255.0f, float(LoadAt<std::uint8_t>(p + 3)) / 255.0f};
    case Format::RGBA32F:
      return {LoadAt<float>(p), LoadAt<float>(p + 4), LoadAt<float>(p + 8), LoadAt<float>(p + 12)};
  }
  return {};
}

void Texture::Pixel(const Color& c, unsigned x, unsigned y, unsigned z) {
  std::byte* p = data_.data() + offset(x, y, z);
  switch (format_) {
    case Format::R8: StoreAt(p, quantize<std::uint8_t>(c.r)); break;
    case Format::R16: StoreAt(p, quantize<std::uint16_t>(c.r)); break;
    case Format::R32F: StoreAt(p, c.r); break;
    case Format::RGBA8:
      for (int i = 0; i < 4; ++i) StoreAt(p + i, quantize<std::uint8_t>(c[i]));
      break;
    case Format::RGBA32F:
      for (int i = 0; i < 4; ++i) StoreAt(p + 4 * i, c[i]);
      break;
  }
  ++revision_;
}

void Texture::AssignId(std::uint64_t id) {
  AURA_ASSERT(id != 0, "aura::Texture::AssignId(): id 0 is reserved");
  AURA_ASSERT(id <= kMaxAssignedId, "aura::Texture::AssignId(): id " + std::to_string(id) + " is above 2^63-1");
  id_ = id;
  std::uint64_t seen = nextId.load();
  while (seen <= id && !nextId.compare_exchange_weak(seen, id + 1)) {
  }
}

std::vector<std::byte>& Texture::MutableData() {
  ++revision_;
  return data_;
}

Texture Texture::Crop(const glm::uvec3& lo, const glm::uvec3& hi) const {
  AURA_ASSERT(Dimension() == 3, "aura::Texture::Crop(): only 3D textures can be cropped");
  AURA_ASSERT(glm::all(glm::lessThan(lo, hi)) && glm::all(glm::lessThanEqual(hi, Size())),
              "aura::Texture::Crop(): need lo < hi <= size");
  const glm::uvec3 n = hi - lo;
  Texture out(format_, n.x, n.y, n.z);
  out.spacing_ = spacing_;
  out.valueRange_ = valueRange_;
  out.direction_ = direction_;
  out.origin_ = origin_ + direction_ * (glm::vec3(lo) * spacing_);
  const std::size_t row = std::size_t(n.x) * BytesPerPixel();
  for (unsigned z = 0; z < n.z; ++z)
    for (unsigned y = 0; y < n.y; ++y)
      std::memcpy(out.data_.data() + out.offset(0, y, z), data_.data() + offset(lo.x, lo.y + y, lo.z + z), row);
  return out;
}

}  // namespace aura
