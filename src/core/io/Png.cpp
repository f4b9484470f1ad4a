// Image::WritePng and Image::ReadPng: PNG files through libpng.
#include "aura/Image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "aura/Error.h"

namespace aura {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

std::uint8_t StraightByte(std::uint8_t premultiplied, std::uint8_t alpha) {
  if (alpha == 0) return 0;
  return std::uint8_t(std::min(255u, (unsigned(premultiplied) * 255u + alpha / 2u) / alpha));
}

std::uint8_t PremultipliedByte(std::uint8_t straight, std::uint8_t alpha) {
  return std::uint8_t((unsigned(straight) * alpha + 127u) / 255u);
}

// Classic libpng API throughout: the simplified one premultiplies 16-bit
// ("linear") pixels with alpha on reading, which would change the values.
//
// The pixels go to PATH.part, which is renamed to PATH once complete: a
// process killed while writing (a display stopped mid-frame) never leaves a
// cut-off PNG under the frame's name, and a reader sees the old file or the
// new one.
void Image::WritePng(const std::string& path) const {
  const std::string part = path + ".part";
  File f(std::fopen(part.c_str(), "wb"));
  if (!f) throw FileError(path + ": cannot open " + part + " for writing");
  struct Remove {  // the partial file, unless it became PATH
    const std::string& file;
    bool keep = false;
    ~Remove() {
      if (!keep) std::remove(file.c_str());
    }
  } cleanup{part};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw FileError(path + ": libpng could not start writing");
  }
  const bool wide = format_ == Format::RGBA32F;
  const std::size_t rowBytes = std::size_t(width_) * (wide ? 8 : 4);
  std::vector<std::uint8_t> rows(rowBytes * height_);
  for (unsigned y = 0; y < height_; ++y)
    for (unsigned x = 0; x < width_; ++x) {
      std::uint8_t* p = rows.data() + std::size_t(y) * rowBytes + std::size_t(x) * (wide ? 8 : 4);
      if (!wide) {
        const auto* q = reinterpret_cast<const std::uint8_t*>(data_.data()) +
                        (std::size_t(height_ - 1 - y) * width_ + x) * 4;  // PNG is top row first
        for (int i = 0; i < 3; ++i) p[i] = StraightByte(q[i], q[3]);
        p[3] = q[3];
        continue;
      }
      const Color c = At(x, height_ - 1 - y);
      const float a = std::clamp(c.a, 0.0f, 1.0f);
      for (int i = 0; i < 4; ++i) {
        const float straight = i == 3 ? a : (a > 0.0f ? std::clamp(c[i] / a, 0.0f, 1.0f) : 0.0f);
        const long v = std::lround(straight * 65535.0f);
        p[2 * i] = std::uint8_t(v >> 8);  // PNG samples are big-endian
        p[2 * i + 1] = std::uint8_t(v & 0xFF);
      }
    }
  std::vector<png_bytep> pointers(height_);
  for (unsigned y = 0; y < height_; ++y) pointers[y] = rows.data() + std::size_t(y) * rowBytes;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw FileError(path + ": libpng failed while writing");
  }
  png_init_io(png, f.get());
  // Frames are written on the display's critical path: the fastest zlib
  // level with the cheap Sub filter (the suite measured the default level
  // at 60% of the display's frame on 2 cores); files are a little larger.
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, width_, height_, wide ? 16 : 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_rows(png, info, pointers.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  // A full disk shows up at the flush or the close, not in libpng.
  const bool written = std::fflush(f.get()) == 0 && !std::ferror(f.get());
  if (std::fclose(f.release()) != 0 || !written) throw FileError(path + ": cannot write " + part);
  if (std::rename(part.c_str(), path.c_str()) != 0) throw FileError(path + ": cannot rename " + part + " to it");
  cleanup.keep = true;
}

Image Image::ReadPng(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw FileError(path + ": cannot read PNG: cannot open the file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw FileError(path + ": libpng could not start reading");
  }
  Image out;
  std::vector<std::uint8_t> rows;
  std::vector<png_bytep> pointers;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw FileError(path + ": cannot read PNG: not a PNG file or corrupt");
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  const unsigned width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  const bool wide = png_get_bit_depth(png, info) == 16;
  png_set_expand(png);  // palette, low-bit grey and tRNS to 8-bit RGB(A)
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xFFFF, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  const std::size_t rowBytes = png_get_rowbytes(png, info);
  rows.resize(rowBytes * height);
  pointers.resize(height);
  for (unsigned y = 0; y < height; ++y) pointers[y] = rows.data() + std::size_t(y) * rowBytes;
  png_read_image(png, pointers.data());
  png_destroy_read_struct(&png, &info, nullptr);

  // 8-bit files give RGBA8, 16-bit ones RGBA32F; rows flip to bottom-up.
  out = Image(wide ? Format::RGBA32F : Format::RGBA8, width, height);
  for (unsigned y = 0; y < height; ++y) {
    const std::uint8_t* src = pointers[height - 1 - y];
    if (!wide) {
      auto* dst = reinterpret_cast<std::uint8_t*>(out.Data()) + std::size_t(y) * width * 4;
      for (std::size_t i = 0; i < std::size_t(width) * 4; i += 4) {
        for (int c = 0; c < 3; ++c) dst[i + c] = PremultipliedByte(src[i + c], src[i + 3]);
        dst[i + 3] = src[i + 3];
      }
      continue;
    }
    auto* dst = reinterpret_cast<float*>(out.Data() + std::size_t(y) * width * 16);
    for (std::size_t i = 0; i < std::size_t(width) * 4; i += 4) {
      const auto sample = [&](std::size_t k) { return float((unsigned(src[2 * k]) << 8) | src[2 * k + 1]) / 65535.0f; };
      const float a = sample(i + 3);
      for (std::size_t c = 0; c < 3; ++c) dst[i + c] = sample(i + c) * a;
      dst[i + 3] = a;
    }
  }
  return out;
}

}  // namespace aura
