#include "core/io/VoxelDecoding.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <type_traits>
#include <vector>

#include "aura/Texture.h"
#include "core/base/Bytes.h"
#include "core/io/FieldText.h"
#include "core/io/Inflater.h"
#include "core/io/VolumeFile.h"

namespace aura {
namespace {

constexpr bool kHostBigEndian = std::endian::native == std::endian::big;

std::uint16_t load16(const std::byte* p, bool swap) {
  const auto v = LoadAt<std::uint16_t>(p);
  return swap ? std::uint16_t((v >> 8) | (v << 8)) : v;
}

float loadFloat(const std::byte* p, bool swap) {
  auto v = LoadAt<std::uint32_t>(p);
  if (swap) v = __builtin_bswap32(v);
  return std::bit_cast<float>(v);
}

std::string sizeText(const VoxelLayout& l) {
  return std::to_string(l.size.x) + " x " + std::to_string(l.size.y) + " x " + std::to_string(l.size.z);
}

// "N bytes (X x Y x Z x B)[ after H header bytes][ once decompressed]"
std::string dataSizeText(const VoxelLayout& layout, const std::string& file, std::size_t headerBytes,
                         bool decompressed) {
  std::string what = std::to_string(voxelDataBytes(layout, file, "data")) + " bytes (" + sizeText(layout) +
                     " x " + std::to_string(voxelBytes(layout.type)) + ")";
  if (headerBytes > 0) what += " after " + std::to_string(headerBytes) + " header bytes";
  if (decompressed) what += " once decompressed";
  return what;
}

void checkDataSize(const VoxelLayout& layout, std::size_t got, const std::string& file,
                   std::size_t headerBytes, bool decompressed) {
  if (got == voxelDataBytes(layout, file, "data")) return;
  throwFieldError(file, "data", dataSizeText(layout, file, headerBytes, decompressed), std::to_string(got));
}

// The data value range that texel 0 and 1 stand for, and how stored values
// map onto it: the natural range of the type, or the options' window.
struct ValueMapping {
  bool windowed = false;
  double lo = 0.0, hi = 1.0;
};

// Extreme NIfTI slopes can leave float's range; a double that does not fit
// must not be converted.
glm::vec2 valueRange(const ValueMapping& m) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return glm::vec2(float(std::clamp(m.lo, -kMax, kMax)), float(std::clamp(m.hi, -kMax, kMax)));
}

ValueMapping windowMapping(const VolumeOptions& options) {
  ValueMapping m;
  if (options.window) {
    m.windowed = true;
    m.lo = double(options.window->x) - double(options.window->y) / 2.0;
    m.hi = double(options.window->x) + double(options.window->y) / 2.0;
  }
  return m;
}

// Every stored type is as wide as its texel format, so the texture's bytes
// hold the file's voxels first and are converted in place: that saves a
// second volume-sized buffer (and its page faults).
//
// 8- and 16-bit voxels go through a table indexed by the stored bit pattern,
// which makes byte order, sign, rescale slope and window one lookup per voxel.
template <typename Stored, typename Texel>
void convertIntegers(const VoxelLayout& layout, const VolumeOptions& options, Texture& texture) {
  static_assert(sizeof(Stored) == sizeof(Texel));
  using Bits = std::make_unsigned_t<Stored>;
  constexpr double kTexelMax = double(std::numeric_limits<Texel>::max());
  constexpr double kStoredMin = double(std::numeric_limits<Stored>::min());
  constexpr double kStoredMax = double(std::numeric_limits<Stored>::max());

  ValueMapping m = windowMapping(options);
  if (!m.windowed) {
    m.lo = layout.slope * kStoredMin + layout.intercept;
    m.hi = layout.slope * kStoredMax + layout.intercept;
  }
  texture.SetValueRange(valueRange(m));
  const bool swap = sizeof(Stored) > 1 && layout.bigEndian != kHostBigEndian;
  if (!m.windowed && !swap && std::is_unsigned_v<Stored>) return;  // texels are the stored values

  std::vector<Texel> table(std::size_t(1) << (8 * sizeof(Stored)));
  for (std::size_t bits = 0; bits < table.size(); ++bits) {
    const double stored = double(Stored(Bits(bits)));
    if (m.windowed) {
      const double value = layout.slope * stored + layout.intercept;
      // Multiplying first keeps halves exact (1023.5 in 1023.5 +- 2047.5 -> 32767.5 -> 32768).
      const double t = std::clamp((value - m.lo) * kTexelMax / (m.hi - m.lo), 0.0, kTexelMax);
      table[bits] = Texel(std::floor(t + 0.5));
    } else {
      table[bits] = Texel(stored - kStoredMin);
    }
  }
  std::vector<std::byte>& bytes = texture.MutableData();
  std::byte* data = bytes.data();
  const std::size_t n = bytes.size() / sizeof(Stored);
  for (std::size_t i = 0; i < n; ++i) {
    Bits bits;
    if constexpr (sizeof(Stored) == 1)
      bits = Bits(data[i]);
    else
      bits = load16(&data[2 * i], swap);
    const Texel t = table[bits];
    std::memcpy(data + i * sizeof(Texel), &t, sizeof(Texel));
  }
}

void convertFloats(const VoxelLayout& layout, const VolumeOptions& options, Texture& texture) {
  const bool swap = layout.bigEndian != kHostBigEndian;
  std::vector<std::byte>& bytes = texture.MutableData();
  std::byte* data = bytes.data();
  const std::size_t n = bytes.size() / 4;
  auto value = [&](std::size_t i) {
    return layout.slope * double(loadFloat(&data[4 * i], swap)) + layout.intercept;
  };

  ValueMapping m = windowMapping(options);
  if (!m.windowed) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = value(i);
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (lo > hi) lo = hi = 0.0;  // no finite value at all
    // A constant volume still needs a range of non-zero width.
    m.lo = lo;
    m.hi = hi > lo ? hi : lo + 1.0;
  }

  const double scale = 1.0 / (m.hi - m.lo);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = value(i);
    const float t = std::isnan(v) ? 0.0f : float(std::clamp((v - m.lo) * scale, 0.0, 1.0));
    std::memcpy(data + 4 * i, &t, 4);
  }
  texture.SetValueRange(valueRange(m));
}

std::shared_ptr<Texture> makeTexture(const VoxelLayout& layout) {
  Texture::Format format = Texture::Format::R8;
  if (voxelBytes(layout.type) == 2) format = Texture::Format::R16;
  if (layout.type == VoxelType::Float32) format = Texture::Format::R32F;
  auto texture = std::make_shared<Texture>(format, layout.size.x, layout.size.y, layout.size.z);
  texture->SetSpacing(layout.spacing);
  texture->SetDirection(layout.direction);
  texture->SetOrigin(layout.origin);
  return texture;
}

// Turns the stored voxels in the texture's bytes into texels.
void convertVoxels(const VoxelLayout& layout, const VolumeOptions& options, Texture& texture) {
  switch (layout.type) {
    case VoxelType::Int8: convertIntegers<std::int8_t, std::uint8_t>(layout, options, texture); break;
    case VoxelType::UInt8: convertIntegers<std::uint8_t, std::uint8_t>(layout, options, texture); break;
    case VoxelType::Int16: convertIntegers<std::int16_t, std::uint16_t>(layout, options, texture); break;
    case VoxelType::UInt16: convertIntegers<std::uint16_t, std::uint16_t>(layout, options, texture); break;
    case VoxelType::Float32: convertFloats(layout, options, texture); break;
  }
}

}  // namespace

std::size_t voxelBytes(VoxelType type) {
  switch (type) {
    case VoxelType::Int8:
    case VoxelType::UInt8: return 1;
    case VoxelType::Int16:
    case VoxelType::UInt16: return 2;
    case VoxelType::Float32: return 4;
  }
  return 1;
}

const char* voxelTypeName(VoxelType type) {
  switch (type) {
    case VoxelType::Int8: return "int8";
    case VoxelType::UInt8: return "uint8";
    case VoxelType::Int16: return "int16";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Float32: return "float32";
  }
  return "?";
}

std::size_t voxelDataBytes(const VoxelLayout& layout, const std::string& file,
                           const std::string& sizeField) {
  std::size_t n = voxelBytes(layout.type);
  if (__builtin_mul_overflow(n, std::size_t(layout.size.x), &n) ||
      __builtin_mul_overflow(n, std::size_t(layout.size.y), &n) ||
      __builtin_mul_overflow(n, std::size_t(layout.size.z), &n) ||
      n > std::size_t(std::numeric_limits<std::ptrdiff_t>::max()))
    throwFieldError(file, sizeField, "a volume that fits in memory",
                    sizeText(layout) + " voxels of " + std::to_string(voxelBytes(layout.type)) + " bytes");
  return n;
}

std::shared_ptr<Texture> decodeVoxels(const VoxelLayout& layout, std::span<const std::byte> data,
                                      const VolumeOptions& options, const std::string& dataFile,
                                      std::size_t headerBytes) {
  checkDataSize(layout, data.size(), dataFile, headerBytes, false);
  auto texture = makeTexture(layout);
  std::memcpy(texture->MutableData().data(), data.data(), data.size());
  convertVoxels(layout, options, *texture);
  return texture;
}

std::shared_ptr<Texture> decodeVoxelFile(const VoxelLayout& layout, const std::string& dataFile,
                                         std::int64_t offset, const VolumeOptions& options,
                                         const std::string& referencedAs) {
  const std::size_t expected = voxelDataBytes(layout, dataFile, "data");
  std::ifstream in = openVolumeFile(dataFile, referencedAs);
  const std::size_t size = fileSize(in);
  // Check the size before reading, so a wrong header costs no big read.
  std::size_t start = offset < 0 ? (size >= expected ? size - expected : 0) : std::size_t(offset);
  const std::size_t got = size >= start ? size - start : 0;
  checkDataSize(layout, got, dataFile, offset < 0 ? 0 : start, false);
  auto texture = makeTexture(layout);
  readRange(in, dataFile, start, texture->MutableData());
  convertVoxels(layout, options, *texture);
  return texture;
}

std::shared_ptr<Texture> decodeVoxelStream(const VoxelLayout& layout, Inflater& stream,
                                           std::size_t headerBytes, const VolumeOptions& options,
                                           const std::string& dataFile) {
  const std::size_t expected = voxelDataBytes(layout, dataFile, "data");
  if (stream.outputBytes() < headerBytes) stream.skip(headerBytes - stream.outputBytes());
  if (stream.outputBytes() < headerBytes) checkDataSize(layout, 0, dataFile, headerBytes, true);
  // A claim far beyond what real scans compress to (deflate's limit is
  // 1032:1) is counted through a small buffer before any texture memory is
  // claimed for it, so a 1 MB stream claiming 1 GiB costs no 1 GiB; a stream
  // that matches is then inflated again into the texture.
  constexpr std::size_t kTrustedRatio = 64;
  const auto checkNoMore = [&] {
    // Inflation stops one byte past the claim: a stream that goes on (a
    // deflate bomb behind a small header) is not inflated to count it.
    if (stream.skip(1) > 0)
      throwFieldError(dataFile, "data", dataSizeText(layout, dataFile, headerBytes, true),
                      "more than " + std::to_string(expected));
  };
  if (expected / kTrustedRatio > stream.inputBytes()) {
    checkDataSize(layout, stream.skip(expected), dataFile, headerBytes, true);
    checkNoMore();
    stream.restart();
    stream.skip(headerBytes);
  }
  auto texture = makeTexture(layout);
  const std::size_t got = stream.read(texture->MutableData());
  checkDataSize(layout, got, dataFile, headerBytes, true);
  checkNoMore();
  convertVoxels(layout, options, *texture);
  return texture;
}

}  // namespace aura
