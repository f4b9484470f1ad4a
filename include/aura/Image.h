// A CPU-side RGBA image: a read-back framebuffer or a composited frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "aura/Math.h"

namespace aura {

// Rows are stored bottom-up, as glReadPixels returns them; WritePng flips.
class Image {
 public:
  enum class Format : std::uint8_t { RGBA8, RGBA32F };

  Image() = default;
  Image(Format format, unsigned width, unsigned height);  // zero-filled

  Format GetFormat() const { return format_; }
  unsigned Width() const { return width_; }
  unsigned Height() const { return height_; }
  std::size_t BytesPerPixel() const { return format_ == Format::RGBA8 ? 4 : 16; }
  std::byte* Data() { return data_.data(); }
  const std::byte* Data() const { return data_.data(); }
  std::size_t ByteSize() const { return data_.size(); }

  Color At(unsigned x, unsigned y) const;  // normalized, premultiplied as stored
  void Set(unsigned x, unsigned y, const Color& c);

  // 8-bit RGBA PNG, top row first; float channels are clamped and rounded.
  void WritePng(const std::string& path) const;
  static Image ReadPng(const std::string& path);  // RGBA8; throws FileError

 private:
  Format format_ = Format::RGBA8;
  unsigned width_ = 0, height_ = 0;
  std::vector<std::byte> data_;
};

}  // namespace aura
