// Volume file loaders: MetaImage, NRRD, NIfTI-1, DICOM series and headerless raw.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace aura {

class Texture;

// How the voxels of a file become texels.
struct VolumeOptions {
  // Window/level in data units (e.g. Hounsfield): center and width. Values
  // center - width/2 .. center + width/2 map to texel 0 .. 1, clamped. When
  // unset: 8-bit data is kept as is; 16-bit and float data map their type's
  // natural range (int16 -32768..32767, uint16 0..65535, float data min..max).
  std::optional<glm::vec2> window;

  // A header's data file must lie in the header's folder (or below it): an
  // absolute name, "..", or a symbolic link out of the folder is refused,
  // so that a header from elsewhere cannot read any file the user can.
  // Set this for headers you trust that name data files elsewhere.
  bool allowDataOutsideHeaderFolder = false;

  // DICOM: the SeriesInstanceUID of the series to load when the files hold
  // several; empty: the files must hold one.
  std::string dicomSeries;

  // For headerless raw files (".raw" or any file given with raw = true).
  bool raw = false;
  glm::uvec3 rawSize{0};
  std::string rawType = "uint8";  // int8 uint8 int16 uint16 float32
  bool rawBigEndian = false;
  std::size_t rawHeaderBytes = 0;
  glm::vec3 rawSpacing{1.0f};
};

// Loads a volume as a 3D texture: 8-bit data as Texture::Format::R8,
// 16-bit as R16, float as R32F; the spacing and orientation are kept and
// ValueRange() says which data values texel 0 and 1 stand for. The format
// follows from the extension: .mhd/.mha, .nrrd/.nhdr, .nii/.nii.gz, .raw
// (needs options); a folder is read as a DICOM series (LoadDicomSeries of
// the DICOM images in it). Throws FileError naming the file, the field and
// what was expected (docs/volumes.md).
std::shared_ptr<Texture> LoadTexture(const std::string& path, const VolumeOptions& options = {});

// Loads the DICOM series in files (one slice per file, any order): sorted
// along the slice normal, data values after RescaleSlope/Intercept (e.g.
// Hounsfield units), spacing from PixelSpacing and the slice positions.
std::shared_ptr<Texture> LoadDicomSeries(const std::vector<std::string>& files, const VolumeOptions& options = {});

}  // namespace aura
