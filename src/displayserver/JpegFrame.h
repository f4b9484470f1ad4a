// A presented frame as the browser viewer sends it: JPEG through libturbojpeg.
#pragma once

#include <cstdint>
#include <vector>

#include "aura/Image.h"

namespace aura {

// The frame over black (its premultiplied colour as it is), top row first, at
// `quality` (1..100); RGBA32F is clamped to [0, 1] and rounded to 8 bits.
// Throws std::runtime_error naming libturbojpeg's reason if encoding fails.
std::vector<std::uint8_t> EncodeJpeg(const Image& image, int quality);

}  // namespace aura
