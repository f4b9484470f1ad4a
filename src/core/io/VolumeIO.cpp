// LoadTexture: picks the reader by the file name (a folder is a DICOM
// series), and reads headerless raw volumes itself (the layout comes from
// the options); LoadDicomSeries.
#include "aura/Volume.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "core/io/FieldText.h"
#include "core/io/VolumeReaders.h"
#include "core/io/VoxelDecoding.h"

namespace aura {
namespace {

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

void checkWindow(const std::string& function, const VolumeOptions& options) {
  if (!options.window) return;
  const glm::vec2 w = *options.window;
  AURA_ASSERT(std::isfinite(w.x) && std::isfinite(w.y) && w.y > 0.0f,
              function + ": window width must be positive and finite");
}

}  // namespace

std::shared_ptr<Texture> LoadTexture(const std::string& path, const VolumeOptions& options) {
  checkWindow("aura::LoadTexture()", options);
  std::error_code ec;
  if (!options.raw && std::filesystem::is_directory(path, ec)) return loadDicomFolder(path, options);
  const std::string name = lowerCase(std::filesystem::path(path).filename().string());
  if (options.raw || name.ends_with(".raw")) return loadRaw(path, options);
  if (name.ends_with(".mhd") || name.ends_with(".mha")) return loadMetaImage(path, options);
  if (name.ends_with(".nrrd") || name.ends_with(".nhdr")) return loadNrrd(path, options);
  if (name.ends_with(".nii") || name.ends_with(".nii.gz")) return loadNifti(path, options);
  throw FileError(path + ": unknown volume format (expected .mhd, .mha, .nrrd, .nhdr, .nii, .nii.gz, .raw or a "
                         "folder of DICOM files)");
}

std::shared_ptr<Texture> LoadDicomSeries(const std::vector<std::string>& files, const VolumeOptions& options) {
  checkWindow("aura::LoadDicomSeries()", options);
  AURA_ASSERT(!files.empty(), "aura::LoadDicomSeries(): no files given");
  return loadDicomFiles(files, options);
}

}  // namespace aura
