// Internal to the volume loaders (VolumeIO, MetaImage, Nrrd, Nifti): the
// voxel layout a header describes, and the shared file, gzip and decoding
// helpers. Errors are FileErrors "<file>: <field>: expected <what>, got
// <what>" (or "<file>: cannot open: <reason>").
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <zlib.h>

#include "aura/Volume.h"

namespace aura {

enum class VoxelType : std::uint8_t { Int8, UInt8, Int16, UInt16, Float32 };

std::size_t voxelBytes(VoxelType type);
const char* voxelTypeName(VoxelType type);  // "int8", "uint8", "int16", "uint16", "float32"

// What a header says about the voxels that follow it.
struct VoxelLayout {
  glm::uvec3 size{0};
  VoxelType type = VoxelType::UInt8;
  bool bigEndian = false;
  glm::vec3 spacing{1.0f};
  // Data value = slope * stored + intercept (NIfTI's scl_slope/scl_inter).
  double slope = 1.0;
  double intercept = 0.0;
};

// The bytes the voxels of layout take; throws FileError naming file and
// sizeField when the count does not fit in memory.
std::size_t voxelDataBytes(const VoxelLayout& layout, const std::string& file,
                           const std::string& sizeField);

// Decodes exactly the voxels of layout from data into a texture as the
// options' window/level says. A wrong data size throws "<dataFile>: data:
// expected N bytes (X x Y x Z x B)[ after H header bytes], got M".
std::shared_ptr<Texture> decodeVoxels(const VoxelLayout& layout, std::span<const std::byte> data,
                                      const VolumeOptions& options, const std::string& dataFile,
                                      std::size_t headerBytes = 0);

// A file's bytes; one that cannot be opened throws "<file>: cannot open:
// <reason>", or "<referencedAs>: cannot open "<file>": <reason>" for a data
// file that a header names (referencedAs is e.g. "x.mhd: ElementDataFile").
std::vector<std::byte> readFileBytes(const std::string& file, const std::string& referencedAs = "");

// Decodes the voxels of layout stored in dataFile from offset on (a negative
// offset means "the last bytes", as MetaImage's HeaderSize and NRRD's byte
// skip -1 do); checks the file size before reading it.
std::shared_ptr<Texture> decodeVoxelFile(const VoxelLayout& layout, const std::string& dataFile,
                                         std::int64_t offset, const VolumeOptions& options,
                                         const std::string& referencedAs = "");

// Inflates a zlib or gzip stream (detected from its header; gzip members
// back to back are one stream) piece by piece, so that voxels can go
// straight into the texture. Corrupt or truncated input throws "<file>:
// <kind>: expected a complete <kind> stream, got corrupt data (<zlib's
// reason>)" or "..., got a truncated stream".
class Inflater {
 public:
  Inflater(std::span<const std::byte> in, std::string file, std::string kind);
  ~Inflater();
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  // Fills out as far as the stream goes: fewer bytes only at its end.
  std::size_t read(std::span<std::byte> out);
  // Reads and drops up to n bytes; returns how many there were.
  std::size_t skip(std::size_t n);
  std::size_t inputBytes() const { return in_.size(); }
  std::size_t outputBytes() const { return outTotal_; }  // read or skipped so far

 private:
  std::span<const std::byte> in_;
  std::string file_, kind_;
  z_stream zs_{};
  std::size_t inPos_ = 0;
  std::size_t outTotal_ = 0;
  bool end_ = false;
};

// Decodes the voxels of layout that follow the first headerBytes decompressed
// bytes of stream (skipping what is not read yet), with decodeVoxels' size
// check ("... after H header bytes once decompressed, got M").
std::shared_ptr<Texture> decodeVoxelStream(const VoxelLayout& layout, Inflater& stream,
                                           std::size_t headerBytes, const VolumeOptions& options,
                                           const std::string& dataFile);

// Resolves a data file named in a header relative to the header's folder.
std::string siblingPath(const std::string& header, const std::string& name);

[[noreturn]] void throwFieldError(const std::string& file, const std::string& field,
                                  const std::string& expected, const std::string& got);
std::string quote(std::string_view s);  // "s" with non-printable bytes as \xNN
std::string numberText(float v);         // the shortest text that reads back as v

// Parses exactly n whitespace-separated numbers; nullopt on any other text.
std::optional<std::vector<double>> parseNumbers(std::string_view text, std::size_t n);
// Parses exactly 3 positive integers that fit a texture size.
std::optional<glm::uvec3> parseSize3(std::string_view text);
std::string_view trim(std::string_view s);
std::string lowerCase(std::string_view s);  // ASCII only, as the formats' keywords are
// A usable voxel spacing: positive, finite and within float's range.
bool isSpacing(double d);

std::shared_ptr<Texture> loadMetaImage(const std::string& path, const VolumeOptions& options);
std::shared_ptr<Texture> loadNrrd(const std::string& path, const VolumeOptions& options);
std::shared_ptr<Texture> loadNifti(const std::string& path, const VolumeOptions& options);

}  // namespace aura
