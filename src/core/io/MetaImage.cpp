// MetaImage (ITK's MetaIO): a text header of "Key = Value" lines, ending with
// ElementDataFile, followed by the data (LOCAL, .mha) or naming a data file
// (.mhd). Format: https://itk.org/Wiki/ITK/MetaIO/Documentation
#include "core/io/VolumeReaders.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "core/io/FieldText.h"
#include "core/io/HeaderReader.h"
#include "core/io/Inflater.h"
#include "core/io/VolumeFile.h"
#include "core/io/VoxelDecoding.h"

namespace aura {
namespace {

constexpr HeaderSyntax kSyntax{.separator = "=", .form = "\"Key = Value\"", .lastKey = "elementdatafile"};

struct Header {
  HeaderFields fields;
  std::size_t end = 0;  // byte after the ElementDataFile line

  const std::string* find(const std::string& key) const { return fields.find(key); }
};

Header parseHeader(const std::string& path, std::span<const std::byte> bytes) {
  HeaderReader reader(path, bytes);
  Header h;
  h.fields = reader.fields(kSyntax);
  h.end = reader.position();
  if (!h.find("ElementDataFile")) throwFieldError(path, "ElementDataFile", "LOCAL or a file name", "nothing");
  return h;
}

bool parseBool(const std::string& path, const Header& h, const std::string& key, bool fallback) {
  const std::string* v = h.find(key);
  if (!v) return fallback;
  const std::string b = lowerCase(*v);
  if (b == "true" || b == "1") return true;
  if (b == "false" || b == "0") return false;
  throwFieldError(path, key, "True or False", quote(*v));
}

VoxelType elementType(const std::string& path, const Header& h) {
  static const std::pair<const char*, VoxelType> kTypes[] = {
      {"MET_CHAR", VoxelType::Int8},    {"MET_UCHAR", VoxelType::UInt8}, {"MET_SHORT", VoxelType::Int16},
      {"MET_USHORT", VoxelType::UInt16}, {"MET_FLOAT", VoxelType::Float32}};
  const char* const kExpected = "MET_CHAR, MET_UCHAR, MET_SHORT, MET_USHORT or MET_FLOAT";
  const std::string* v = h.find("ElementType");
  if (!v) throwFieldError(path, "ElementType", kExpected, "nothing");
  for (const auto& [name, type] : kTypes)
    if (*v == name) return type;
  throwFieldError(path, "ElementType", kExpected, quote(*v));
}

VoxelLayout parseLayout(const std::string& path, const Header& h) {
  VoxelLayout layout;
  const std::string* ndims = h.find("NDims");
  if (!ndims) throwFieldError(path, "NDims", "3", "nothing");
  if (*ndims != "3") throwFieldError(path, "NDims", "3", quote(*ndims));

  const std::string* dims = h.find("DimSize");
  if (!dims) throwFieldError(path, "DimSize", "3 positive integers", "nothing");
  const std::optional<glm::uvec3> size = parseSize3(*dims);
  if (!size) throwFieldError(path, "DimSize", "3 positive integers", quote(*dims));
  layout.size = *size;

  if (const std::string* channels = h.find("ElementNumberOfChannels"); channels && *channels != "1")
    throwFieldError(path, "ElementNumberOfChannels", "1", quote(*channels));
  layout.type = elementType(path, h);

  if (const std::string* spacing = h.find("ElementSpacing")) {
    const auto s = parseNumbers(*spacing, 3);
    if (!s || !std::all_of(s->begin(), s->end(), isSpacing))
      throwFieldError(path, "ElementSpacing", "3 positive numbers", quote(*spacing));
    layout.spacing = glm::vec3(float((*s)[0]), float((*s)[1]), float((*s)[2]));
  }

  // MetaIO writes either name; BinaryDataByteOrderMSB is the older one.
  const bool msb = parseBool(path, h, "BinaryDataByteOrderMSB", false);
  layout.bigEndian = parseBool(path, h, "ElementByteOrderMSB", msb);
  if (!parseBool(path, h, "BinaryData", true))
    throwFieldError(path, "BinaryData", "True (text data is not supported)", quote(*h.find("BinaryData")));
  return layout;
}

std::int64_t headerSize(const std::string& path, const Header& h) {
  const std::string* v = h.find("HeaderSize");
  if (!v) return 0;
  std::int64_t n = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), n);
  if (ec != std::errc() || end != v->data() + v->size() || n < -1)
    throwFieldError(path, "HeaderSize", "an integer >= -1", quote(*v));
  return n;
}

}  // namespace

std::shared_ptr<Texture> loadMetaImage(const std::string& path, const VolumeOptions& options) {
  const std::vector<std::byte> bytes = readFileBytes(path);
  const Header h = parseHeader(path, bytes);
  const VoxelLayout layout = parseLayout(path, h);
  const bool compressed = parseBool(path, h, "CompressedData", false);
  const std::int64_t skip = headerSize(path, h);

  const std::string& dataName = *h.find("ElementDataFile");
  const bool local = lowerCase(dataName) == "local";
  if (dataName.empty() || lowerCase(dataName) == "list" || dataName.find('%') != std::string::npos)
    throwFieldError(path, "ElementDataFile", "LOCAL or a single file name", quote(dataName));
  if (skip != 0 && (local || compressed))
    throwFieldError(path, "HeaderSize", "0 for LOCAL or compressed data", quote(*h.find("HeaderSize")));

  const std::string dataFile = local ? path : dataFilePath(path, "ElementDataFile", dataName, options);
  const std::string referencedAs = path + ": ElementDataFile";
  if (!compressed) {
    if (local)
      return decodeVoxels(layout, std::span(bytes).subspan(h.end), options, path, h.end);
    return decodeVoxelFile(layout, dataFile, skip, options, referencedAs);
  }
  std::vector<std::byte> detached;
  if (!local) detached = readFileBytes(dataFile, referencedAs);
  Inflater stream(local ? std::span(bytes).subspan(h.end) : std::span<const std::byte>(detached), dataFile, "zlib");
  return decodeVoxelStream(layout, stream, 0, options, dataFile);
}

}  // namespace aura
