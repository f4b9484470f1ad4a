// A CPU-side RGBA image: a read-back framebuffer or a composited frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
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
  // A copy of `pixels`, rows as Data()'s (no zero fill first); UsageError
  // unless they are exactly width x height pixels of `format`.
  Image(Format format, unsigned width, unsigned height, std::span<const std::byte> pixels);

  Format GetFormat() const { return format_; }
  unsigned Width() const { return width_; }
  unsigned Height() const { return height_; }
  std::size_t BytesPerPixel() const { return format_ == Format::RGBA8 ? 4 : 16; }
  std::byte* Data() { return data_.data(); }
  const std::byte* Data() const { return data_.data(); }
  std::size_t ByteSize() const { return data_.size(); }

  Color At(unsigned x, unsigned y) const;  // normalized, premultiplied as stored
  void Set(unsigned x, unsigned y, const Color& c);

  // RGBA PNG, top row first, with straight alpha as the format means
  // (viewers show translucent pixels right): 8-bit for RGBA8 (StraightByte
  // per channel), 16-bit for RGBA32F (colour / alpha, clamped to [0, 1]
  // and rounded to 1/65535).
  void WritePng(const std::string& path) const;
  // RGBA8 from an 8-bit PNG (PremultipliedByte per channel: exactly the
  // image WritePng wrote), RGBA32F from a 16-bit one, premultiplied again
  // (grey, palette and opaque files are expanded to RGBA); throws FileError.
  static Image ReadPng(const std::string& path);

 private:
  Format format_ = Format::RGBA8;
  unsigned width_ = 0, height_ = 0;
  std::vector<std::byte> data_;
};

// 8-bit premultiplied <-> straight colour at alpha a, each rounded to
// nearest: PremultipliedByte(StraightByte(c, a), a) == c for every c <= a,
// so an RGBA8 frame survives a PNG round trip bit for bit.
std::uint8_t StraightByte(std::uint8_t premultiplied, std::uint8_t alpha);
std::uint8_t PremultipliedByte(std::uint8_t straight, std::uint8_t alpha);

}  // namespace aura
