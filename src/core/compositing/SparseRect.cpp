#include "core/compositing/SparseRect.h"

#include <cstdint>
#include <cstring>
#include <string>

namespace aura {

bool AppendRect(std::vector<std::byte>& out, const Image& image, const Region& region, std::size_t limit) {
  const Region b = ActiveBounds(image, region);
  if (out.size() + kSparseRectBytes + b.Pixels() * image.BytesPerPixel() > limit) return false;
  const std::size_t at = out.size();
  out.resize(at + kSparseRectBytes);
  const std::uint32_t rect[4] = {b.x - region.x, b.y - region.y, b.w, b.h};
  std::memcpy(out.data() + at, rect, sizeof rect);
  AppendRows(out, image, b);
  return true;
}

EncodedRegion ParseRect(std::span<const std::byte> body, const Region& region, Image::Format format) {
  const auto fail = [&](const std::string& why) { BadSparseRegion(region, format, why); };
  const std::size_t bpp = BytesPerPixel(format);
  if (body.size() < kSparseRectBytes)
    fail("rect: " + std::to_string(body.size()) + " bytes after the header, expected at least " +
         std::to_string(kSparseRectBytes));
  std::uint32_t v[4];
  std::memcpy(v, body.data(), sizeof v);
  const Region rect{v[0], v[1], v[2], v[3]};
  if (!Contains(Region{0, 0, region.w, region.h}, rect)) fail("rect " + rect.ToString() + " is outside the region");
  const std::span<const std::byte> pixels = body.subspan(kSparseRectBytes);
  if (pixels.size() != rect.Pixels() * bpp)
    fail("rect " + rect.ToString() + ": " + std::to_string(pixels.size()) + " pixel bytes, expected " +
         std::to_string(rect.Pixels() * bpp));
  return EncodedRegion{kSparseRectMode, Region{region.x + rect.x, region.y + rect.y, rect.w, rect.h}, pixels};
}

}  // namespace aura
