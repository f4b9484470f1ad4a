// A 1D, 2D or 3D texture held in CPU memory, uploaded by the renderer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "aura/Math.h"

namespace aura {

// The dimension follows from the sizes given, as in Aura: Texture(f, x) is
// 1D, Texture(f, x, y) 2D, Texture(f, x, y, z) 3D. Texels are stored x
// fastest, then y, then z. Pixel() reads and writes normalized colours:
// single-channel formats read as (v, v, v, 1) and write from the red
// component; integer formats clamp to [0, 1] and round to nearest.
class Texture {
 public:
  enum class Format : std::uint8_t { R8, R16, R32F, RGBA8, RGBA32F };

  Texture(Format format, unsigned x, unsigned y = 0, unsigned z = 0);

  Format GetFormat() const { return format_; }
  unsigned Dimension() const;               // 1, 2 or 3
  unsigned SizeX() const { return x_; }
  unsigned SizeY() const { return y_; }     // 0 for 1D
  unsigned SizeZ() const { return z_; }     // 0 for 1D and 2D
  glm::uvec3 Size() const;                  // unused sizes as 1
  std::size_t BytesPerPixel() const;
  static std::size_t BytesPerPixel(Format format);
  // The bytes a texture of this format and size holds (unused sizes as 0 or
  // 1), or none where that does not fit in std::size_t.
  static std::optional<std::size_t> DataSize(Format format, unsigned x, unsigned y, unsigned z);

  Color Pixel(unsigned x, unsigned y = 0, unsigned z = 0) const;
  void Pixel(const Color& c, unsigned x, unsigned y = 0, unsigned z = 0);

  const std::vector<std::byte>& Data() const { return data_; }
  std::vector<std::byte>& MutableData();    // bumps the revision

  // Physical size of one voxel (e.g. mm), kept from the file.
  const glm::vec3& Spacing() const { return spacing_; }
  void SetSpacing(const glm::vec3& s) { spacing_ = s; }
  // Where a volume lies in physical (patient) space, in the LPS frame of
  // DICOM and ITK (+x towards the patient's left, +y posterior, +z
  // superior; docs/volumes.md): Direction()'s columns are the unit
  // directions of the texel x, y and z axes, and Origin() is the centre of
  // texel (0, 0, 0), in Spacing()'s unit. Texel (i, j, k) lies at
  // Origin() + Direction() * (glm::vec3(i, j, k) * Spacing()). Defaults:
  // identity and 0 (a volume in voxel order at the origin).
  const glm::mat3& Direction() const { return direction_; }
  void SetDirection(const glm::mat3& d) { direction_ = d; }
  const glm::vec3& Origin() const { return origin_; }
  void SetOrigin(const glm::vec3& o) { origin_ = o; }
  // The data values that texel values 0 and 1 stand for (e.g. Hounsfield
  // units after window/level), so transfer functions can be given in data units.
  const glm::vec2& ValueRange() const { return valueRange_; }
  void SetValueRange(const glm::vec2& r) { valueRange_ = r; }

  // Incremented on every change, so renderers and replicas know when to re-upload.
  std::uint64_t Revision() const { return revision_; }
  // Unique in the process, like node ids; replicas keep the master's (AssignId).
  std::uint64_t Id() const { return id_; }
  void AssignId(std::uint64_t id);

  // A new 3D texture holding texels [lo, hi) of this one. Spacing, value
  // range and direction are kept; the origin moves to texel lo, so the crop
  // lies where its texels lay in this one.
  Texture Crop(const glm::uvec3& lo, const glm::uvec3& hi) const;

 private:
  std::size_t offset(unsigned x, unsigned y, unsigned z) const;

  Format format_;
  unsigned x_, y_, z_;
  std::vector<std::byte> data_;
  glm::vec3 spacing_{1.0f};
  glm::mat3 direction_{1.0f};
  glm::vec3 origin_{0.0f};
  glm::vec2 valueRange_{0.0f, 1.0f};
  std::uint64_t revision_ = 0;
  std::uint64_t id_;
};

}  // namespace aura
