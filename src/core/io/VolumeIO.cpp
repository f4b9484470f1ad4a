#include "aura/Volume.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <type_traits>

#include <zlib.h>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "core/io/VolumeReaders.h"

namespace aura {
namespace {

constexpr bool kHostBigEndian = std::endian::native == std::endian::big;

std::uint16_t load16(const std::byte* p, bool swap) {
  std::uint16_t v;
  std::memcpy(&v, p, sizeof v);
  return swap ? std::uint16_t((v >> 8) | (v << 8)) : v;
}

float loadFloat(const std::byte* p, bool swap) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  if (swap) v = __builtin_bswap32(v);
  return std::bit_cast<float>(v);
}

std::string sizeText(const VoxelLayout& l) {
  return std::to_string(l.size.x) + " x " + std::to_string(l.size.y) + " x " + std::to_string(l.size.z);
}

void checkDataSize(const VoxelLayout& layout, std::size_t got, const std::string& file,
                   std::size_t headerBytes, bool decompressed) {
  const std::size_t expected = voxelDataBytes(layout, file, "data");
  if (got == expected) return;
  std::string what = std::to_string(expected) + " bytes (" + sizeText(layout) + " x " +
                     std::to_string(voxelBytes(layout.type)) + ")";
  if (headerBytes > 0) what += " after " + std::to_string(headerBytes) + " header bytes";
  if (decompressed) what += " once decompressed";
  throwFieldError(file, "data", what, std::to_string(got));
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

[[noreturn]] void throwCannotOpen(const std::string& file, const std::string& referencedAs,
                                  const std::string& reason) {
  if (referencedAs.empty()) throw FileError(file + ": cannot open: " + reason);
  throw FileError(referencedAs + ": cannot open \"" + file + "\": " + reason);
}

std::ifstream openFile(const std::string& file, const std::string& referencedAs) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throwCannotOpen(file, referencedAs, "is a directory");
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) throwCannotOpen(file, referencedAs, errno != 0 ? std::strerror(errno) : "unknown error");
  return in;
}

void readRange(std::ifstream& in, const std::string& file, std::size_t offset, std::span<std::byte> out) {
  in.seekg(std::streamoff(offset));
  errno = 0;
  if (!in.read(reinterpret_cast<char*>(out.data()), std::streamsize(out.size())))
    throw FileError(file + ": cannot read: " + (errno != 0 ? std::strerror(errno) : "read failed"));
}

std::size_t fileSize(std::ifstream& in) {
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  return size < 0 ? 0 : std::size_t(size);
}

std::shared_ptr<Texture> makeTexture(const VoxelLayout& layout) {
  Texture::Format format = Texture::Format::R8;
  if (voxelBytes(layout.type) == 2) format = Texture::Format::R16;
  if (layout.type == VoxelType::Float32) format = Texture::Format::R32F;
  auto texture = std::make_shared<Texture>(format, layout.size.x, layout.size.y, layout.size.z);
  texture->SetSpacing(layout.spacing);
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

std::optional<VoxelType> rawType(const std::string& name) {
  for (VoxelType t : {VoxelType::Int8, VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16,
                      VoxelType::Float32})
    if (name == voxelTypeName(t)) return t;
  return std::nullopt;
}

std::shared_ptr<Texture> loadRaw(const std::string& path, const VolumeOptions& options) {
  VoxelLayout layout;
  const glm::uvec3 s = options.rawSize;
  if (s.x == 0 || s.y == 0 || s.z == 0)
    throwFieldError(path, "rawSize", "3 positive sizes",
                    std::to_string(s.x) + " x " + std::to_string(s.y) + " x " + std::to_string(s.z));
  layout.size = s;
  const std::optional<VoxelType> type = rawType(options.rawType);
  if (!type) throwFieldError(path, "rawType", "int8, uint8, int16, uint16 or float32", quote(options.rawType));
  layout.type = *type;
  layout.bigEndian = options.rawBigEndian;
  const glm::vec3 sp = options.rawSpacing;
  if (!(sp.x > 0.0f && sp.y > 0.0f && sp.z > 0.0f) || !std::isfinite(sp.x + sp.y + sp.z))
    throwFieldError(path, "rawSpacing", "3 positive numbers",
                    numberText(sp.x) + " " + numberText(sp.y) + " " + numberText(sp.z));
  layout.spacing = sp;
  const std::size_t header = std::min<std::size_t>(options.rawHeaderBytes, INT64_MAX);
  return decodeVoxelFile(layout, path, std::int64_t(header), options);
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

std::vector<std::byte> readFileBytes(const std::string& file, const std::string& referencedAs) {
  std::ifstream in = openFile(file, referencedAs);
  std::vector<std::byte> bytes(fileSize(in));
  readRange(in, file, 0, bytes);
  return bytes;
}

std::shared_ptr<Texture> decodeVoxelFile(const VoxelLayout& layout, const std::string& dataFile,
                                         std::int64_t offset, const VolumeOptions& options,
                                         const std::string& referencedAs) {
  const std::size_t expected = voxelDataBytes(layout, dataFile, "data");
  std::ifstream in = openFile(dataFile, referencedAs);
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

Inflater::Inflater(std::span<const std::byte> in, std::string file, std::string kind)
    : in_(in), file_(std::move(file)), kind_(std::move(kind)) {
  // 15 + 32: the largest window, with zlib or gzip header detected automatically.
  if (inflateInit2(&zs_, 15 + 32) != Z_OK) throw FileError(file_ + ": " + kind_ + ": cannot start zlib");
}

Inflater::~Inflater() { inflateEnd(&zs_); }

std::size_t Inflater::read(std::span<std::byte> out) {
  std::size_t outPos = 0;
  while (outPos < out.size() && !end_) {
    const uInt inChunk = uInt(std::min<std::size_t>(in_.size() - inPos_, UINT_MAX));
    const uInt outChunk = uInt(std::min<std::size_t>(out.size() - outPos, UINT_MAX));
    zs_.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in_.data() + inPos_));
    zs_.avail_in = inChunk;
    zs_.next_out = reinterpret_cast<Bytef*>(out.data() + outPos);
    zs_.avail_out = outChunk;
    const int rc = inflate(&zs_, Z_NO_FLUSH);
    inPos_ += inChunk - zs_.avail_in;
    outPos += outChunk - zs_.avail_out;
    if (rc == Z_STREAM_END) {
      // gzip allows several members back to back (e.g. from cat a.gz b.gz).
      const bool another = in_.size() - inPos_ >= 2 && in_[inPos_] == std::byte{0x1f} &&
                           in_[inPos_ + 1] == std::byte{0x8b};
      if (another)
        inflateReset(&zs_);
      else
        end_ = true;
    } else if (rc == Z_OK || rc == Z_BUF_ERROR) {
      // inflate gives all the output it can: room left over with all input
      // used means the stream ends early.
      if (inPos_ == in_.size() && zs_.avail_out > 0)
        throwFieldError(file_, kind_, "a complete " + kind_ + " stream", "a truncated stream");
    } else {
      throwFieldError(file_, kind_, "a complete " + kind_ + " stream",
                      std::string("corrupt data (") + (zs_.msg ? zs_.msg : "zlib error " + std::to_string(rc)) + ")");
    }
  }
  outTotal_ += outPos;
  return outPos;
}

std::size_t Inflater::skip(std::size_t n) {
  std::vector<std::byte> scratch(std::min<std::size_t>(n, 1 << 16));
  std::size_t skipped = 0;
  while (skipped < n) {
    const std::size_t want = std::min(n - skipped, scratch.size());
    const std::size_t got = read(std::span(scratch).first(want));
    skipped += got;
    if (got < want) break;
  }
  return skipped;
}

std::shared_ptr<Texture> decodeVoxelStream(const VoxelLayout& layout, Inflater& stream,
                                           std::size_t headerBytes, const VolumeOptions& options,
                                           const std::string& dataFile) {
  const std::size_t expected = voxelDataBytes(layout, dataFile, "data");
  if (stream.outputBytes() < headerBytes) stream.skip(headerBytes - stream.outputBytes());
  if (stream.outputBytes() < headerBytes) checkDataSize(layout, 0, dataFile, headerBytes, true);
  // Deflate compresses at most 1032:1, so a header claiming more than that
  // is wrong before any texture memory is claimed for it: count what the
  // stream holds instead.
  constexpr std::size_t kMaxDeflateRatio = 1032;
  if (expected / kMaxDeflateRatio > stream.inputBytes() + 1) {
    checkDataSize(layout, stream.skip(std::numeric_limits<std::size_t>::max()), dataFile, headerBytes, true);
  }
  auto texture = makeTexture(layout);
  const std::size_t got = stream.read(texture->MutableData());
  checkDataSize(layout, got + stream.skip(std::numeric_limits<std::size_t>::max()), dataFile, headerBytes, true);
  convertVoxels(layout, options, *texture);
  return texture;
}

std::string siblingPath(const std::string& header, const std::string& name) {
  const std::filesystem::path p(name);
  if (p.is_absolute()) return name;
  const std::filesystem::path dir = std::filesystem::path(header).parent_path();
  return dir.empty() ? name : (dir / p).string();
}

void throwFieldError(const std::string& file, const std::string& field, const std::string& expected,
                     const std::string& got) {
  throw FileError(file + ": " + field + ": expected " + expected + ", got " + got);
}

std::string quote(std::string_view s) {
  std::string q = "\"";
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
      q += char(c);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      q += "\\x";
      q += kHex[c >> 4];
      q += kHex[c & 15];
    }
  }
  return q + "\"";
}

bool isSpacing(double d) { return d > 0.0 && d <= double(std::numeric_limits<float>::max()); }

std::string numberText(float v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string lowerCase(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

namespace {

std::vector<std::string_view> tokens(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != '\t') ++j;
    if (j > i) out.push_back(text.substr(i, j - i));
    i = j;
  }
  return out;
}

}  // namespace

std::optional<std::vector<double>> parseNumbers(std::string_view text, std::size_t n) {
  const std::vector<std::string_view> t = tokens(trim(text));
  if (t.size() != n) return std::nullopt;
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [end, ec] = std::from_chars(t[i].data(), t[i].data() + t[i].size(), values[i]);
    if (ec != std::errc() || end != t[i].data() + t[i].size()) return std::nullopt;
  }
  return values;
}

std::optional<glm::uvec3> parseSize3(std::string_view text) {
  const std::vector<std::string_view> t = tokens(trim(text));
  if (t.size() != 3) return std::nullopt;
  glm::uvec3 size;
  for (int i = 0; i < 3; ++i) {
    const auto [end, ec] = std::from_chars(t[i].data(), t[i].data() + t[i].size(), size[i]);
    if (ec != std::errc() || end != t[i].data() + t[i].size() || size[i] == 0 ||
        size[i] > unsigned(std::numeric_limits<int>::max()))
      return std::nullopt;
  }
  return size;
}

std::shared_ptr<Texture> LoadTexture(const std::string& path, const VolumeOptions& options) {
  if (options.window) {
    const glm::vec2 w = *options.window;
    AURA_ASSERT(std::isfinite(w.x) && std::isfinite(w.y) && w.y > 0.0f,
                "aura::LoadTexture(): window width must be positive and finite");
  }
  const std::string name = lowerCase(std::filesystem::path(path).filename().string());
  if (options.raw || name.ends_with(".raw")) return loadRaw(path, options);
  if (name.ends_with(".mhd") || name.ends_with(".mha")) return loadMetaImage(path, options);
  if (name.ends_with(".nrrd") || name.ends_with(".nhdr")) return loadNrrd(path, options);
  if (name.ends_with(".nii") || name.ends_with(".nii.gz")) return loadNifti(path, options);
  throw FileError(path + ": unknown volume format (expected .mhd, .mha, .nrrd, .nhdr, .nii, .nii.gz or .raw)");
}

}  // namespace aura
