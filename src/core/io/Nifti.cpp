// NIfTI-1 single files (.nii, .nii.gz): a 348-byte binary header, then the
// voxels from vox_offset on. The header's byte order is the data's; it shows
// in sizeof_hdr, which reads 348 only in the right order. Format:
// https://nifti.nimh.nih.gov/pub/dist/src/niftilib/nifti1.h
#include "core/io/VolumeReaders.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "core/base/Bytes.h"
#include "core/io/FieldText.h"
#include "core/io/Inflater.h"
#include "core/io/VolumeFile.h"
#include "core/io/VoxelDecoding.h"

namespace aura {
namespace {

constexpr std::size_t kHeaderBytes = 348;
constexpr std::size_t kDimOffset = 40, kDatatypeOffset = 70, kBitpixOffset = 72, kPixdimOffset = 76,
                      kVoxOffsetOffset = 108, kSlopeOffset = 112, kInterOffset = 116, kQformCodeOffset = 252,
                      kSformCodeOffset = 254, kQuaternOffset = 256, kQoffsetOffset = 268, kSrowOffset = 280,
                      kMagicOffset = 344;

// NIfTI's world space is RAS (+x right, +y anterior, +z superior); Aura's is
// LPS, as DICOM's: x and y change sign.
const glm::mat3 kRasToLps(glm::vec3(-1, 0, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, 1));

// Reads the header's fields in its own byte order.
class HeaderReader {
 public:
  HeaderReader(std::span<const std::byte> header, bool swap) : header_(header), swap_(swap) {}

  std::int16_t i16(std::size_t offset) const {
    const auto v = LoadAt<std::uint16_t>(&header_[offset]);
    return std::int16_t(swap_ ? std::uint16_t((v >> 8) | (v << 8)) : v);
  }
  std::uint32_t u32(std::size_t offset) const {
    const auto v = LoadAt<std::uint32_t>(&header_[offset]);
    return swap_ ? __builtin_bswap32(v) : v;
  }
  float f32(std::size_t offset) const { return std::bit_cast<float>(u32(offset)); }

 private:
  std::span<const std::byte> header_;
  bool swap_;
};

struct DataType {
  int code;
  VoxelType type;
};
constexpr DataType kDataTypes[] = {{2, VoxelType::UInt8},
                                   {4, VoxelType::Int16},
                                   {16, VoxelType::Float32},
                                   {256, VoxelType::Int8},
                                   {512, VoxelType::UInt16}};

// "(a, b, c) (d, e, f) (g, h, i)": the columns of m.
std::string columnsText(const glm::mat3& m) {
  std::string s;
  for (int c = 0; c < 3; ++c)
    s += std::string(c ? " (" : "(") + numberText(m[c][0]) + ", " + numberText(m[c][1]) + ", " +
         numberText(m[c][2]) + ")";
  return s;
}

// The voxel-to-world mapping nifti1.h describes: the sform (srow_x/y/z)
// when sform_code > 0, else the qform (quaternion, qfac in pixdim[0] and
// qoffset) when qform_code > 0, else none (pixdim only: voxel order).
void readOrientation(const std::string& path, const HeaderReader& r, VoxelLayout& layout) {
  glm::mat3 axes(1.0f);
  glm::vec3 origin(0.0f);
  const char* field = "srow_x, srow_y, srow_z";
  if (r.i16(kSformCodeOffset) > 0) {
    for (int row = 0; row < 3; ++row) {
      const std::size_t srow = kSrowOffset + 16 * std::size_t(row);
      for (int col = 0; col < 3; ++col) axes[col][row] = r.f32(srow + 4 * std::size_t(col));
      origin[row] = r.f32(srow + 12);
    }
  } else if (r.i16(kQformCodeOffset) > 0) {
    field = "quatern_b, quatern_c, quatern_d";
    double b = r.f32(kQuaternOffset), c = r.f32(kQuaternOffset + 4), d = r.f32(kQuaternOffset + 8);
    double a = 1.0 - (b * b + c * c + d * d);
    if (a < 1e-7) {  // b, c, d describe a 180-degree turn: normalize them, as nifti1_io does
      const double n = 1.0 / std::sqrt(b * b + c * c + d * d);
      b *= n, c *= n, d *= n, a = 0.0;
    } else {
      a = std::sqrt(a);
    }
    const float qfac = r.f32(kPixdimOffset) < 0.0f ? -1.0f : 1.0f;
    axes = glm::mat3(glm::vec3(a * a + b * b - c * c - d * d, 2 * (b * c + a * d), 2 * (b * d - a * c)),
                     glm::vec3(2 * (b * c - a * d), a * a + c * c - b * b - d * d, 2 * (c * d + a * b)),
                     qfac * glm::vec3(2 * (b * d + a * c), 2 * (c * d - a * b), a * a + d * d - b * b - c * c));
    for (int i = 0; i < 3; ++i) origin[i] = r.f32(kQoffsetOffset + 4 * std::size_t(i));
  } else {
    return;
  }
  for (int col = 0; col < 3; ++col) {
    const float length = glm::length(axes[col]);
    if (!std::isfinite(length) || !(length > 0.0f) || !std::isfinite(origin[col]))
      throwFieldError(path, field, "3 finite, non-zero axes and a finite offset",
                      columnsText(axes) + " at " + numberText(origin.x) + ", " + numberText(origin.y) + ", " +
                          numberText(origin.z));
  }
  for (int col = 0; col < 3; ++col) axes[col] /= glm::length(axes[col]);
  layout.direction = kRasToLps * axes;
  layout.origin = kRasToLps * origin;
}

struct Parsed {
  VoxelLayout layout;
  std::size_t voxOffset = 0;
};

Parsed parseHeader(const std::string& path, std::span<const std::byte> file) {
  if (file.size() < kHeaderBytes)
    throwFieldError(path, "header", std::to_string(kHeaderBytes) + " bytes", std::to_string(file.size()));
  std::uint32_t sizeofHdr;
  std::memcpy(&sizeofHdr, file.data(), 4);
  const bool hostBig = std::endian::native == std::endian::big;
  bool swap = false;
  if (sizeofHdr != kHeaderBytes) {
    swap = true;
    if (__builtin_bswap32(sizeofHdr) != kHeaderBytes)
      throwFieldError(path, "sizeof_hdr", "348 (NIfTI-1)",
                      std::to_string(std::int32_t(hostBig ? __builtin_bswap32(sizeofHdr) : sizeofHdr)));
  }
  const HeaderReader r(file, swap);

  const std::string_view magic(reinterpret_cast<const char*>(&file[kMagicOffset]), 4);
  if (magic != std::string_view("n+1\0", 4)) {
    const std::string got = quote(magic.substr(0, std::min<std::size_t>(magic.find('\0'), 4)));
    throwFieldError(path, "magic", magic == std::string_view("ni1\0", 4)
                                       ? "\"n+1\" (a single .nii file, not a .hdr/.img pair)"
                                       : "\"n+1\"",
                    got);
  }

  Parsed p;
  const int rank = r.i16(kDimOffset);
  if (rank < 1 || rank > 7) throwFieldError(path, "dim[0]", "1 to 7", std::to_string(rank));
  std::string dims;
  bool extraAxes = false;
  for (int i = 1; i <= rank; ++i) {
    dims += (i > 1 ? " x " : "") + std::to_string(r.i16(kDimOffset + 2 * i));
    if (i > 3 && r.i16(kDimOffset + 2 * i) != 1) extraAxes = true;
  }
  // Trailing axes of size 1 (e.g. one time point) still make a 3D volume.
  if (rank < 3 || extraAxes)
    throwFieldError(path, "dim", "a 3D volume", std::to_string(rank) + " dimensions (" + dims + ")");
  for (int i = 0; i < 3; ++i) {
    const int n = r.i16(kDimOffset + 2 * (i + 1));
    if (n < 1) throwFieldError(path, "dim", "3 positive sizes", quote(dims));
    p.layout.size[i] = unsigned(n);
  }

  const int datatype = r.i16(kDatatypeOffset);
  const auto dt = std::find_if(std::begin(kDataTypes), std::end(kDataTypes),
                               [&](const DataType& d) { return d.code == datatype; });
  if (dt == std::end(kDataTypes))
    throwFieldError(path, "datatype", "2 (uint8), 4 (int16), 16 (float32), 256 (int8) or 512 (uint16)",
                    std::to_string(datatype));
  p.layout.type = dt->type;
  const int bitpix = r.i16(kBitpixOffset);
  if (std::size_t(bitpix) != 8 * voxelBytes(dt->type))
    throwFieldError(path, "bitpix", std::to_string(8 * voxelBytes(dt->type)) + " for datatype " +
                                        std::to_string(datatype),
                    std::to_string(bitpix));
  p.layout.bigEndian = hostBig != swap;

  for (int i = 0; i < 3; ++i) {
    // pixdim may be negative (a flipped axis) or 0 (unknown): spacing is the magnitude, else 1.
    const float d = std::abs(r.f32(kPixdimOffset + 4 * std::size_t(i + 1)));
    p.layout.spacing[i] = std::isfinite(d) && d > 0.0f ? d : 1.0f;
  }

  readOrientation(path, r, p.layout);

  const float voxOffset = r.f32(kVoxOffsetOffset);
  if (!(voxOffset >= float(kHeaderBytes) && voxOffset < 1e9f) || voxOffset != std::floor(voxOffset))
    throwFieldError(path, "vox_offset", "a whole number >= 348", numberText(voxOffset));
  p.voxOffset = std::size_t(voxOffset);

  // scl_slope 0 means "no scaling" (nifti1.h).
  const float slope = r.f32(kSlopeOffset), inter = r.f32(kInterOffset);
  if (std::isfinite(slope) && slope != 0.0f) {
    p.layout.slope = slope;
    p.layout.intercept = std::isfinite(inter) ? inter : 0.0f;
  }
  return p;
}

}  // namespace

std::shared_ptr<Texture> loadNifti(const std::string& path, const VolumeOptions& options) {
  const std::vector<std::byte> bytes = readFileBytes(path);
  if (!lowerCase(std::filesystem::path(path).filename().string()).ends_with(".gz")) {
    const Parsed p = parseHeader(path, bytes);
    const std::span<const std::byte> data = std::span(bytes).subspan(std::min(p.voxOffset, bytes.size()));
    return decodeVoxels(p.layout, data, options, path, p.voxOffset);
  }
  // The header says how many bytes follow: inflate it alone, then the voxels
  // straight into the texture.
  Inflater stream(bytes, path, "gzip");
  std::vector<std::byte> header(kHeaderBytes);
  header.resize(stream.read(header));
  const Parsed p = parseHeader(path, header);
  return decodeVoxelStream(p.layout, stream, p.voxOffset, options, path);
}

}  // namespace aura
