#include "displayserver/JpegFrame.h"

#include <turbojpeg.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "aura/Error.h"

namespace aura {

std::vector<std::uint8_t> EncodeJpeg(const Image& image, int quality) {
  AURA_ASSERT(quality >= 1 && quality <= 100, "aura::EncodeJpeg(): quality must be in 1..100");
  const unsigned w = image.Width(), h = image.Height();
  if (w == 0 || h == 0) throw std::runtime_error("JPEG of an empty frame");
  std::vector<std::uint8_t> rgba;
  const unsigned char* pixels = reinterpret_cast<const unsigned char*>(image.Data());
  if (image.GetFormat() == Image::Format::RGBA32F) {
    rgba.resize(std::size_t(w) * h * 4);
    const float* f = reinterpret_cast<const float*>(image.Data());
    for (std::size_t i = 0; i < rgba.size(); ++i)
      rgba[i] = std::uint8_t(std::lround(std::clamp(f[i], 0.0f, 1.0f) * 255.0f));
    pixels = rgba.data();
  }
  const std::unique_ptr<void, int (*)(tjhandle)> handle(tjInitCompress(), tjDestroy);
  if (!handle) throw std::runtime_error(std::string("JPEG: ") + tjGetErrorStr2(nullptr));
  unsigned char* out = nullptr;
  unsigned long size = 0;
  // The image's rows are bottom-up; the alpha byte is ignored (over black).
  if (tjCompress2(handle.get(), pixels, int(w), 0, int(h), TJPF_RGBX, &out, &size, TJSAMP_420, quality,
                  TJFLAG_BOTTOMUP) != 0) {
    const std::string why = tjGetErrorStr2(handle.get());
    tjFree(out);
    throw std::runtime_error("JPEG of a " + std::to_string(w) + "x" + std::to_string(h) + " frame: " + why);
  }
  std::vector<std::uint8_t> jpeg(out, out + size);
  tjFree(out);
  return jpeg;
}

}  // namespace aura
