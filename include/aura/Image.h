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

  // RGBA PNG, top row first: 8-bit for RGBA8, 16-bit for RGBA32F (channels
  // clamped to [0, 1] and rounded, so within 7.7e-6 of the float values).
  void WritePng(const std::string& path) const;
  // RGBA8 from an 8-bit PNG, RGBA32F from a 16-bit one (grey, palette and
  // opaque files are expanded to RGBA); throws FileError.
  static Image ReadPng(const std::string& path);

 private:
  Format format_ = Format::RGBA8;
  unsigned width_ = 0, height_ = 0;
  std::vector<std::byte> data_;
};

}  // namespace aura
