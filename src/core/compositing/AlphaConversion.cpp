#include "core/compositing/AlphaConversion.h"

#include <cstdint>

namespace aura {
namespace {

template <class Byte, class Float>
void convert(Image& image, Byte byte, Float wide) {
  const std::size_t pixels = std::size_t(image.Width()) * image.Height();
  if (image.GetFormat() == Image::Format::RGBA8) {
    auto* p = reinterpret_cast<std::uint8_t*>(image.Data());
    for (std::size_t i = 0; i < pixels * 4; i += 4)
      for (int c = 0; c < 3; ++c) p[i + c] = byte(p[i + c], p[i + 3]);
    return;
  }
  auto* p = reinterpret_cast<float*>(image.Data());
  for (std::size_t i = 0; i < pixels * 4; i += 4)
    for (int c = 0; c < 3; ++c) p[i + c] = wide(p[i + c], p[i + 3]);
}

}  // namespace

void ToStraightAlpha(Image& image) {
  convert(image, StraightByte, [](float c, float a) { return a > 0.0f ? c / a : 0.0f; });
}

void ToPremultipliedAlpha(Image& image) {
  convert(image, PremultipliedByte, [](float c, float a) { return c * a; });
}

}  // namespace aura
