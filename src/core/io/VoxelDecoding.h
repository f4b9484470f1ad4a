// Internal to the volume loaders: the voxel layout a header describes, and
// turning stored voxels (in memory, in a file, in a compressed stream) into
// a texture's texels as the options' window/level says.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "aura/Volume.h"

namespace aura {

class Inflater;

enum class VoxelType : std::uint8_t { Int8, UInt8, Int16, UInt16, Float32 };

std::size_t voxelBytes(VoxelType type);
const char* voxelTypeName(VoxelType type);  // "int8", "uint8", "int16", "uint16", "float32"

// What a header says about the voxels that follow it.
struct VoxelLayout {
  glm::uvec3 size{0};
  VoxelType type = VoxelType::UInt8;
  bool bigEndian = false;
  glm::vec3 spacing{1.0f};
  // Orientation in LPS, as Texture::Direction() and Origin() give it.
  glm::mat3 direction{1.0f};
  glm::vec3 origin{0.0f};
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

// Decodes the voxels of layout stored in dataFile from offset on (a negative
// offset means "the last bytes", as MetaImage's HeaderSize and NRRD's byte
// skip -1 do); checks the file size before reading it.
std::shared_ptr<Texture> decodeVoxelFile(const VoxelLayout& layout, const std::string& dataFile,
                                         std::int64_t offset, const VolumeOptions& options,
                                         const std::string& referencedAs = "");

// Decodes the voxels of layout that follow the first headerBytes decompressed
// bytes of stream (skipping what is not read yet), with decodeVoxels' size
// check ("... after H header bytes once decompressed, got M").
std::shared_ptr<Texture> decodeVoxelStream(const VoxelLayout& layout, Inflater& stream,
                                           std::size_t headerBytes, const VolumeOptions& options,
                                           const std::string& dataFile);

}  // namespace aura
