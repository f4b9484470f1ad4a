#include "core/compositing/Sparse.h"

#include <cstring>

#include "aura/Error.h"
#include "core/base/Bytes.h"
#include "core/compositing/SparseRect.h"
#include "core/compositing/SparseRle.h"

namespace aura {

void BadSparseRegion(const Region& region, Image::Format format, const std::string& why) {
  throw DecodeError("sparse region " + region.ToString() + " (" + FormatName(format) + "): " + why);
}

EncodedRegion ParseEncoded(std::span<const std::byte> bytes, const Region& region, Image::Format format) {
  const auto fail = [&](const std::string& why) { BadSparseRegion(region, format, why); };
  const std::size_t bpp = BytesPerPixel(format);
  if (bytes.size() < kSparseHeaderBytes)
    fail(std::to_string(bytes.size()) + " bytes, shorter than the " + std::to_string(kSparseHeaderBytes) +
         "-byte header");
  const auto mode = std::uint8_t(bytes[0]);
  if (bytes[1] != std::byte{0} || bytes[2] != std::byte{0} || bytes[3] != std::byte{0})
    fail("header bytes 1-3 are not zero");
  const std::span<const std::byte> body = bytes.subspan(kSparseHeaderBytes);
  switch (mode) {
    case kSparseDenseMode:
      if (body.size() != region.Pixels() * bpp)
        fail("dense: " + std::to_string(body.size()) + " pixel bytes, expected " +
             std::to_string(region.Pixels() * bpp));
      return EncodedRegion{mode, region, body};
    case kSparseRectMode:
      return ParseRect(body, region, format);
    case kSparseRleMode:
      return ParseRuns(body, region, format);
    default:
      fail("mode " + std::to_string(mode) + " (expected 0 dense, 1 rect or 2 rle)");
  }
  return {};
}

std::vector<std::byte> EncodeRegion(const Image& image, const Region& region, Sparse sparse,
                                    std::size_t spareCapacity) {
  CheckInside(image, region, "aura::EncodeRegion()");
  AURA_ASSERT(region.Pixels() <= 0xFFFFFFFFu,
              "aura::EncodeRegion(): region " + region.ToString() + " has more pixels than a run count holds");
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t dense = kSparseHeaderBytes + region.Pixels() * bpp;
  std::vector<std::byte> out;
  out.reserve(dense + spareCapacity);
  const auto header = [&](std::uint8_t mode) {
    out.assign(kSparseHeaderBytes, std::byte{0});
    out[0] = std::byte{mode};
  };
  if (sparse == Sparse::Rect) {
    header(kSparseRectMode);
    if (AppendRect(out, image, region, dense)) return out;
  } else if (sparse == Sparse::Rle) {
    header(kSparseRleMode);
    if (AppendRuns(out, image, region, dense)) return out;
  }
  header(kSparseDenseMode);
  AppendRows(out, image, region);
  return out;
}

Region PasteEncoded(std::span<const std::byte> encoded, const Region& region, Image& image) {
  CheckInside(image, region, "aura::PasteEncoded()");
  const EncodedRegion e = ParseEncoded(encoded, region, image.GetFormat());
  const std::size_t bpp = image.BytesPerPixel();
  if (e.mode == kSparseRleMode)
    ForEachRunPiece(e.body, region, bpp, [&](const Region& piece, const std::byte* p) {
      std::memcpy(image.Data() + (std::size_t(piece.y) * image.Width() + piece.x) * bpp, p, piece.w * bpp);
    });
  else
    UnpackRegion(e.body, e.bounds, image);
  return e.bounds;
}

}  // namespace aura
