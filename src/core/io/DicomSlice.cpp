#include "core/io/DicomSlice.h"

#include <algorithm>
#include <filesystem>

#include <gdcmAttribute.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmTrace.h>
#include <gdcmUIDs.h>

#include "aura/Error.h"
#include "core/io/FieldText.h"

namespace aura {
namespace {

// GDCM reports what it cannot read on stderr; the reader's errors say it.
void quietGdcm() {
  static const bool kQuiet = [] {
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
    gdcm::Trace::SetDebug(false);
    return true;
  }();
  (void)kQuiet;
}

// A text value without its padding (DICOM pads to even lengths with a space or NUL).
std::string text(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element) {
  const gdcm::Tag tag(group, element);
  if (!ds.FindDataElement(tag)) return {};
  const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
  if (!bv || !bv->GetPointer()) return {};
  std::string s(bv->GetPointer(), bv->GetLength());
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return std::string(trim(s));
}

// A value of several numbers (DS, IS) with its backslashes as spaces, as
// errors show it and parseNumbers reads it.
std::string values(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element) {
  std::string s = text(ds, group, element);
  std::replace(s.begin(), s.end(), '\\', ' ');
  return s;
}

template <std::uint16_t Group, std::uint16_t Element>
unsigned unsignedShort(const gdcm::DataSet& ds, unsigned fallback) {
  if (!ds.FindDataElement(gdcm::Tag(Group, Element))) return fallback;
  gdcm::Attribute<Group, Element> a;
  a.SetFromDataSet(ds);
  return unsigned(a.GetValue());
}

}  // namespace

std::optional<DicomSlice> readDicomSlice(const std::string& file) {
  quietGdcm();
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  if (!reader.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010))) return std::nullopt;
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  if (!ds.FindDataElement(gdcm::Tag(0x0028, 0x0010))) return std::nullopt;

  DicomSlice s;
  s.file = file;
  s.seriesUid = text(ds, 0x0020, 0x000e);
  s.description = text(ds, 0x0008, 0x103e);
  s.transferSyntax = text(reader.GetFile().GetHeader(), 0x0002, 0x0010);
  std::error_code ec;
  s.fileBytes = std::size_t(std::filesystem::file_size(file, ec));
  s.rows = unsignedShort<0x0028, 0x0010>(ds, 0);
  s.columns = unsignedShort<0x0028, 0x0011>(ds, 0);
  s.bitsAllocated = unsignedShort<0x0028, 0x0100>(ds, 0);
  s.bitsStored = unsignedShort<0x0028, 0x0101>(ds, s.bitsAllocated);
  s.pixelRepresentation = unsignedShort<0x0028, 0x0103>(ds, 0);
  s.samplesPerPixel = unsignedShort<0x0028, 0x0002>(ds, 1);
  if (const auto f = parseNumbers(values(ds, 0x0028, 0x0008), 1); f && (*f)[0] >= 1.0) s.frames = unsigned((*f)[0]);

  s.positionText = values(ds, 0x0020, 0x0032);
  if (const auto p = parseNumbers(s.positionText, 3)) s.position = glm::dvec3((*p)[0], (*p)[1], (*p)[2]);
  s.orientationText = values(ds, 0x0020, 0x0037);
  if (const auto o = parseNumbers(s.orientationText, 6))
    std::copy(o->begin(), o->end(), s.orientation.emplace().begin());
  s.pixelSpacingText = values(ds, 0x0028, 0x0030);
  if (const auto p = parseNumbers(s.pixelSpacingText, 2)) s.pixelSpacing = glm::dvec2((*p)[0], (*p)[1]);
  if (const auto v = parseNumbers(values(ds, 0x0028, 0x1053), 1)) s.slope = (*v)[0];
  if (const auto v = parseNumbers(values(ds, 0x0028, 0x1052), 1)) s.intercept = (*v)[0];
  for (std::uint16_t element : {0x0088, 0x0050})
    if (const auto v = parseNumbers(values(ds, 0x0018, element), 1); v && isSpacing((*v)[0]) && !s.sliceSpacing)
      s.sliceSpacing = (*v)[0];
  return s;
}

bool uncompressedSyntax(const std::string& uid) {
  return uid.empty() || uid == "1.2.840.10008.1.2" || uid == "1.2.840.10008.1.2.1" || uid == "1.2.840.10008.1.2.2";
}

std::string transferSyntaxName(const std::string& uid) {
  gdcm::UIDs uids;
  if (!uids.SetFromUID(uid.c_str()) || !uids.GetName()) return "unknown";
  return uids.GetName();
}

void readDicomPixels(const DicomSlice& slice, std::span<std::byte> out) {
  quietGdcm();
  gdcm::ImageReader reader;
  reader.SetFileName(slice.file.c_str());
  const auto cannot = [&] {
    throwFieldError(slice.file, "pixel data", "pixel data GDCM can decode",
                    "transfer syntax " + slice.transferSyntax + " (" + transferSyntaxName(slice.transferSyntax) + ")");
  };
  if (!reader.Read()) cannot();
  const gdcm::Image& image = reader.GetImage();
  if (image.GetBufferLength() != out.size())
    throwFieldError(slice.file, "pixel data", std::to_string(out.size()) + " bytes",
                    std::to_string(image.GetBufferLength()));
  if (!image.GetBuffer(reinterpret_cast<char*>(out.data()))) cannot();
}

}  // namespace aura
