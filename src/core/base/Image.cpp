#include "aura/Image.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "aura/Error.h"

namespace aura {
namespace {

std::uint8_t toByte(float v) { return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

}  // namespace

Image::Image(Format format, unsigned width, unsigned height)
    : format_(format), width_(width), height_(height),
      data_(std::size_t(width) * height * (format == Format::RGBA8 ? 4 : 16)) {}

Image::Image(Format format, unsigned width, unsigned height, std::span<const std::byte> pixels)
    : format_(format), width_(width), height_(height), data_(pixels.begin(), pixels.end()) {
  const std::size_t expected = std::size_t(width) * height * BytesPerPixel();
  AURA_ASSERT(data_.size() == expected, "aura::Image(): " + std::to_string(pixels.size()) + " bytes for " +
                                            std::to_string(width) + "x" + std::to_string(height) + " pixels (expected " +
                                            std::to_string(expected) + ")");
}

Color Image::At(unsigned x, unsigned y) const {
  AURA_ASSERT(x < width_ && y < height_, "aura::Image::At(): coordinates out of range");
  const std::byte* p = data_.data() + (std::size_t(y) * width_ + x) * BytesPerPixel();
  if (format_ == Format::RGBA8)
    return Color(float(p[0]), float(p[1]), float(p[2]), float(p[3])) / 255.0f;
  Color c;
  std::memcpy(&c[0], p, 16);
  return c;
}

void Image::Set(unsigned x, unsigned y, const Color& c) {
  AURA_ASSERT(x < width_ && y < height_, "aura::Image::Set(): coordinates out of range");
  std::byte* p = data_.data() + (std::size_t(y) * width_ + x) * BytesPerPixel();
  if (format_ == Format::RGBA8) {
    for (int i = 0; i < 4; ++i) p[i] = std::byte{toByte(c[i])};
  } else {
    std::memcpy(p, &c[0], 16);
  }
}

}  // namespace aura
