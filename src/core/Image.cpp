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

std::uint8_t toByte(float v) { return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

}  // namespace

Image::Image(Format format, unsigned width, unsigned height)
    : format_(format), width_(width), height_(height),
      data_(std::size_t(width) * height * (format == Format::RGBA8 ? 4 : 16)) {}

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

void Image::WritePng(const std::string& path) const {
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw FileError(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw FileError(path + ": libpng could not start writing");
  }
  std::vector<std::uint8_t> rows(std::size_t(width_) * height_ * 4);
  for (unsigned y = 0; y < height_; ++y)
    for (unsigned x = 0; x < width_; ++x) {
      const Color c = At(x, height_ - 1 - y);  // PNG is top row first
      for (int i = 0; i < 4; ++i) rows[(std::size_t(y) * width_ + x) * 4 + i] = toByte(c[i]);
    }
  std::vector<png_bytep> pointers(height_);
  for (unsigned y = 0; y < height_; ++y) pointers[y] = rows.data() + std::size_t(y) * width_ * 4;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw FileError(path + ": libpng failed while writing");
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, width_, height_, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_rows(png, info, pointers.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
}

Image Image::ReadPng(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str()))
    throw FileError(path + ": cannot read PNG: " + image.message);
  image.format = PNG_FORMAT_RGBA;
  Image out(Format::RGBA8, image.width, image.height);
  // Negative stride: libpng writes the top row last, matching our bottom-up rows.
  const png_int_32 stride = -png_int_32(PNG_IMAGE_ROW_STRIDE(image));
  if (!png_image_finish_read(&image, nullptr, out.Data(), stride, nullptr))
    throw FileError(path + ": cannot read PNG: " + image.message);
  return out;
}

}  // namespace aura
