// Internal to the DICOM reader: what one DICOM file holds about its slice
// (read by GDCM, up to the pixel data) and its decoded pixels.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include <glm/glm.hpp>

namespace aura {

struct DicomSlice {
  std::string file;
  std::string seriesUid;       // (0020,000E) SeriesInstanceUID
  std::string description;     // (0008,103E) SeriesDescription
  std::string transferSyntax;  // (0002,0010) TransferSyntaxUID
  std::size_t fileBytes = 0;
  unsigned rows = 0, columns = 0;
  unsigned bitsAllocated = 0, bitsStored = 0;
  unsigned pixelRepresentation = 0;  // 0 unsigned, 1 signed
  unsigned samplesPerPixel = 1;
  unsigned frames = 1;               // (0028,0008) NumberOfFrames
  // The texts of the geometry fields ("" when absent; backslashes between
  // values as spaces) and their numbers.
  std::string positionText, orientationText, pixelSpacingText;
  std::optional<glm::dvec3> position;                 // (0020,0032) ImagePositionPatient
  std::optional<std::array<double, 6>> orientation;   // (0020,0037) ImageOrientationPatient
  std::optional<glm::dvec2> pixelSpacing;             // (0028,0030) PixelSpacing: rows, columns
  double slope = 1.0, intercept = 0.0;                // (0028,1053), (0028,1052)
  std::optional<double> sliceSpacing;                 // SpacingBetweenSlices, else SliceThickness
};

// The slice that file holds; nullopt when it is no DICOM image (not DICOM,
// or no Rows: a DICOMDIR, a report).
std::optional<DicomSlice> readDicomSlice(const std::string& file);

// Decodes the slice's pixels (rows x columns x bytes, native byte order)
// into out; "<file>: pixel data: expected pixel data GDCM can decode, got
// transfer syntax <uid> (<name>)" when GDCM cannot.
void readDicomPixels(const DicomSlice& slice, std::span<std::byte> out);

// Whether the transfer syntax stores pixels uncompressed (implicit or
// explicit VR, either byte order), so the file holds all their bytes.
bool uncompressedSyntax(const std::string& uid);

// The name of a transfer syntax, e.g. "Explicit VR Little Endian"; "unknown".
std::string transferSyntaxName(const std::string& uid);

}  // namespace aura
