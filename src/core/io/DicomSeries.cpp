// DICOM series (via GDCM): one file per slice, from a folder or a list of
// files. Slices are sorted by ImagePositionPatient along the slice normal
// (ImageOrientationPatient's row x column), checked for one size, pixel
// type, orientation, rescale and an even slice spacing, and stacked into
// a texture whose data values are RescaleSlope x stored + RescaleIntercept.
#include "core/io/VolumeReaders.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "core/base/Bytes.h"
#include "core/io/DicomSlice.h"
#include "core/io/FieldText.h"
#include "core/io/VoxelDecoding.h"

namespace aura {
namespace {

constexpr double kTolerance = 1e-4;  // for direction cosines and pixel spacings

std::string seriesText(const std::string& uid, const std::vector<DicomSlice>& slices) {
  return (uid.empty() ? std::string("(no SeriesInstanceUID)") : uid) + " (" +
         (slices.front().description.empty() ? "" : quote(slices.front().description) + ", ") +
         std::to_string(slices.size()) + (slices.size() == 1 ? " file)" : " files)");
}

// The slices of the one series to load: the only one, or options.dicomSeries.
std::vector<DicomSlice> pickSeries(const std::string& what, std::vector<DicomSlice> slices,
                                   const VolumeOptions& options) {
  std::vector<std::pair<std::string, std::vector<DicomSlice>>> series;  // in the order first seen
  for (DicomSlice& s : slices) {
    auto it = std::find_if(series.begin(), series.end(), [&](const auto& e) { return e.first == s.seriesUid; });
    if (it == series.end()) it = series.insert(series.end(), {s.seriesUid, {}});
    it->second.push_back(std::move(s));
  }
  std::string list;
  for (const auto& [uid, members] : series) list += (list.empty() ? "" : ", ") + seriesText(uid, members);
  if (!options.dicomSeries.empty()) {
    for (auto& [uid, members] : series)
      if (uid == options.dicomSeries) return std::move(members);
    throwFieldError(what, "VolumeOptions::dicomSeries", "one of " + list, quote(options.dicomSeries));
  }
  if (series.size() > 1)
    throwFieldError(what, "DICOM series",
                    "one series (pick one by its SeriesInstanceUID with VolumeOptions::dicomSeries)",
                    std::to_string(series.size()) + ": " + list);
  return std::move(series.front().second);
}

// The first slice decides; every other must agree.
VoxelLayout checkSlices(const std::vector<DicomSlice>& slices) {
  const DicomSlice& a = slices.front();
  if (a.samplesPerPixel != 1)
    throwFieldError(a.file, "SamplesPerPixel", "1 (grey scale)", std::to_string(a.samplesPerPixel));
  if (a.frames != 1) throwFieldError(a.file, "NumberOfFrames", "1 (one slice per file)", std::to_string(a.frames));
  if (a.bitsAllocated != 8 && a.bitsAllocated != 16)
    throwFieldError(a.file, "BitsAllocated", "8 or 16", std::to_string(a.bitsAllocated));
  if (a.rows == 0 || a.columns == 0) throwFieldError(a.file, "Rows, Columns", "positive sizes", "0");
  if (!a.orientation)
    throwFieldError(a.file, "ImageOrientationPatient", "6 numbers",
                    a.orientationText.empty() ? "nothing" : quote(a.orientationText));
  if (!a.pixelSpacing || !isSpacing(a.pixelSpacing->x) || !isSpacing(a.pixelSpacing->y))
    throwFieldError(a.file, "PixelSpacing", "2 positive numbers",
                    a.pixelSpacingText.empty() ? "nothing" : quote(a.pixelSpacingText));

  const auto sizeText = [](const DicomSlice& s) { return std::to_string(s.columns) + " x " + std::to_string(s.rows); };
  const auto typeText = [](const DicomSlice& s) {
    return std::string(s.pixelRepresentation ? "int" : "uint") + std::to_string(s.bitsAllocated);
  };
  const auto near = [](double x, double y) { return std::abs(x - y) <= kTolerance * std::max(1.0, std::abs(x)); };
  const std::string as = " (as in " + a.file + ")";
  for (const DicomSlice& s : slices) {
    if (!s.position)
      throwFieldError(s.file, "ImagePositionPatient", "3 numbers",
                      s.positionText.empty() ? "nothing" : quote(s.positionText));
    if (s.rows != a.rows || s.columns != a.columns)
      throwFieldError(s.file, "Columns x Rows", sizeText(a) + as, sizeText(s));
    if (s.bitsAllocated != a.bitsAllocated || s.pixelRepresentation != a.pixelRepresentation)
      throwFieldError(s.file, "pixel type", typeText(a) + as, typeText(s));
    if (!s.orientation || !std::equal(a.orientation->begin(), a.orientation->end(), s.orientation->begin(), near))
      throwFieldError(s.file, "ImageOrientationPatient", quote(a.orientationText) + as, quote(s.orientationText));
    if (!s.pixelSpacing || !near(a.pixelSpacing->x, s.pixelSpacing->x) || !near(a.pixelSpacing->y, s.pixelSpacing->y))
      throwFieldError(s.file, "PixelSpacing", quote(a.pixelSpacingText) + as, quote(s.pixelSpacingText));
    // Before any voxel memory is claimed: an uncompressed file holds every pixel byte.
    const std::size_t pixelBytes = std::size_t(s.rows) * s.columns * (s.bitsAllocated / 8);
    if (uncompressedSyntax(s.transferSyntax) && s.fileBytes < pixelBytes)
      throwFieldError(s.file, "pixel data",
                      "at least " + std::to_string(pixelBytes) + " bytes (" + sizeText(s) + " x " +
                          std::to_string(s.bitsAllocated / 8) + ")",
                      "a file of " + std::to_string(s.fileBytes) + " bytes");
    if (s.slope != a.slope || s.intercept != a.intercept)
      throwFieldError(s.file, "RescaleSlope, RescaleIntercept",
                      numberText(float(a.slope)) + ", " + numberText(float(a.intercept)) + as,
                      numberText(float(s.slope)) + ", " + numberText(float(s.intercept)));
  }

  VoxelLayout layout;
  layout.size = glm::uvec3(a.columns, a.rows, unsigned(slices.size()));
  const bool sign = a.pixelRepresentation != 0;
  layout.type = a.bitsAllocated == 8 ? (sign ? VoxelType::Int8 : VoxelType::UInt8)
                                     : (sign ? VoxelType::Int16 : VoxelType::UInt16);
  layout.bigEndian = std::endian::native == std::endian::big;  // GDCM decodes to native order
  layout.slope = a.slope;
  layout.intercept = a.intercept;
  // PixelSpacing is (between rows, between columns), i.e. (y, x).
  layout.spacing = glm::vec3(float(a.pixelSpacing->y), float(a.pixelSpacing->x), 1.0f);
  return layout;
}

// Sorts the slices along the normal, checks that they are evenly spaced,
// and sets the layout's z spacing, direction and origin.
void sortAlongNormal(const std::string& what, std::vector<DicomSlice>& slices, VoxelLayout& layout) {
  const std::array<double, 6>& o = *slices.front().orientation;
  const glm::dvec3 row(o[0], o[1], o[2]), column(o[3], o[4], o[5]);
  const glm::dvec3 normal = glm::cross(row, column);
  if (!(glm::length(normal) > 0.5))  // unit cosines at right angles give 1
    throwFieldError(slices.front().file, "ImageOrientationPatient", "two unit vectors at right angles",
                    quote(slices.front().orientationText));
  const auto along = [&](const DicomSlice& s) { return glm::dot(*s.position, normal); };
  std::stable_sort(slices.begin(), slices.end(), [&](const auto& a, const auto& b) { return along(a) < along(b); });

  glm::dvec3 axis = glm::normalize(normal);
  double spacing = slices.front().sliceSpacing.value_or(1.0);
  if (slices.size() > 1) {
    std::vector<double> steps;
    for (std::size_t i = 1; i < slices.size(); ++i) steps.push_back(along(slices[i]) - along(slices[i - 1]));
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    const double step = sorted[sorted.size() / 2];
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (steps[i] < kTolerance)
        throwFieldError(slices[i + 1].file, "ImagePositionPatient",
                        "a slice position of its own", "the one of " + slices[i].file);
      if (std::abs(steps[i] - step) > 0.01 * step)
        throwFieldError(what, "slice positions", "slices every " + numberText(float(step)) + " mm",
                        numberText(float(steps[i])) + " mm between " + slices[i].file + " and " +
                            slices[i + 1].file + " (a missing slice?)");
    }
    // Along the first-to-last line, so that a tilted stack (gantry tilt) is placed right.
    const glm::dvec3 span = *slices.back().position - *slices.front().position;
    axis = glm::normalize(span);
    spacing = glm::length(span) / double(slices.size() - 1);
  }
  layout.spacing.z = float(spacing);
  layout.direction = glm::mat3(glm::vec3(glm::normalize(row)), glm::vec3(glm::normalize(column)), glm::vec3(axis));
  layout.origin = glm::vec3(*slices.front().position);
}

// Pixels whose BitsStored is less than BitsAllocated may carry other bits
// above: keep the stored bits, sign-extended for signed data.
template <typename T>
void keepStoredBits(std::span<std::byte> pixels, unsigned bitsStored, bool sign) {
  constexpr unsigned kBits = 8 * sizeof(T);
  if (bitsStored == 0 || bitsStored >= kBits) return;
  const T mask = T((1u << bitsStored) - 1), top = T(1u << (bitsStored - 1));
  for (std::size_t i = 0; i < pixels.size(); i += sizeof(T)) {
    T v = LoadAt<T>(&pixels[i]);
    v &= mask;
    if (sign && (v & top)) v |= T(~mask);
    StoreAt(&pixels[i], v);
  }
}

std::shared_ptr<Texture> loadSlices(const std::string& what, std::vector<DicomSlice> slices,
                                    const VolumeOptions& options) {
  slices = pickSeries(what, std::move(slices), options);
  VoxelLayout layout = checkSlices(slices);
  sortAlongNormal(what, slices, layout);
  const std::size_t sliceBytes = std::size_t(layout.size.x) * layout.size.y * voxelBytes(layout.type);
  std::vector<std::byte> voxels(voxelDataBytes(layout, what, "slices"));
  for (std::size_t k = 0; k < slices.size(); ++k)
    readDicomPixels(slices[k], std::span(voxels).subspan(k * sliceBytes, sliceBytes));
  const DicomSlice& a = slices.front();
  if (a.bitsAllocated == 8)
    keepStoredBits<std::uint8_t>(voxels, a.bitsStored, a.pixelRepresentation != 0);
  else
    keepStoredBits<std::uint16_t>(voxels, a.bitsStored, a.pixelRepresentation != 0);
  return decodeVoxels(layout, voxels, options, what);
}

}  // namespace

std::shared_ptr<Texture> loadDicomFolder(const std::string& folder, const VolumeOptions& options) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
    if (entry.is_regular_file(ec)) files.push_back(entry.path().string());
  if (ec) throw FileError(folder + ": cannot open: " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<DicomSlice> slices;
  for (const std::string& f : files)
    if (std::optional<DicomSlice> s = readDicomSlice(f)) slices.push_back(std::move(*s));
  if (slices.empty())
    throwFieldError(folder, "DICOM series", "a folder of DICOM images",
                    files.empty()       ? "an empty folder"
                    : files.size() == 1 ? "1 file that is no DICOM image"
                                        : std::to_string(files.size()) + " files that are no DICOM images");
  return loadSlices(folder, std::move(slices), options);
}

std::shared_ptr<Texture> loadDicomFiles(const std::vector<std::string>& files, const VolumeOptions& options) {
  std::vector<DicomSlice> slices;
  for (const std::string& f : files) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(f, ec))
      throw FileError(f + ": cannot open: " +
                      (std::filesystem::exists(f, ec) ? "not a regular file" : "No such file or directory"));
    std::optional<DicomSlice> s = readDicomSlice(f);
    if (!s) throwFieldError(f, "DICOM", "a DICOM image", "a file that is none");
    slices.push_back(std::move(*s));
  }
  const std::string what = files.size() == 1 ? files.front()
                                             : files.front() + " and " + std::to_string(files.size() - 1) + " more";
  return loadSlices(what, std::move(slices), options);
}

}  // namespace aura
