// NRRD (Teem's "nearly raw raster data"): a magic line NRRD000x, then
// "field: value" lines up to a blank line, then the data (.nrrd), or a
// "data file" field naming where it is (.nhdr). Format:
// http://teem.sourceforge.net/nrrd/format.html
#include "core/io/VolumeReaders.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "core/io/FieldText.h"
#include "core/io/HeaderReader.h"
#include "core/io/Inflater.h"
#include "core/io/VolumeFile.h"
#include "core/io/VoxelDecoding.h"

namespace aura {
namespace {

// "#" starts a comment; "key:=value" lines are NRRD's key/value pairs, which no field reads.
bool isComment(std::string_view line) { return line.front() == '#' || line.find(":=") != std::string_view::npos; }

constexpr HeaderSyntax kSyntax{
    .separator = ": ", .form = "\"field: value\"", .shownBytes = 80, .blankLineEnds = true, .isComment = isComment};

struct Header {
  HeaderFields fields;
  std::size_t dataStart = 0;  // byte after the blank line (attached data)

  // NRRD0001 spelled some fields without their space ("byteskip").
  const std::string* find(const std::string& field) const {
    for (const std::string& key : {field, std::string(field).erase(std::min(field.find(' '), field.size()), 1)})
      if (const std::string* v = fields.find(key)) return v;
    return nullptr;
  }
};

Header parseHeader(const std::string& path, std::span<const std::byte> bytes) {
  HeaderReader reader(path, bytes);
  const std::optional<std::string_view> magic = reader.line();
  if (!magic) throwFieldError(path, "magic", "\"NRRD0001\" to \"NRRD0005\"", "an empty file");
  if (magic->size() != 8 || magic->substr(0, 7) != "NRRD000" || (*magic)[7] < '1' || (*magic)[7] > '5')
    throwFieldError(path, "magic", "\"NRRD0001\" to \"NRRD0005\"", quote(magic->substr(0, 40)));
  Header h;
  h.fields = reader.fields(kSyntax);
  h.dataStart = reader.position();
  return h;
}

const std::string& required(const std::string& path, const Header& h, const std::string& field,
                            const std::string& expected) {
  const std::string* v = h.find(field);
  if (!v) throwFieldError(path, field, expected, "nothing");
  return *v;
}

VoxelType sampleType(const std::string& path, const Header& h) {
  static const std::pair<const char*, VoxelType> kTypes[] = {
      {"signed char", VoxelType::Int8},         {"int8", VoxelType::Int8},
      {"int8_t", VoxelType::Int8},              {"uchar", VoxelType::UInt8},
      {"unsigned char", VoxelType::UInt8},      {"uint8", VoxelType::UInt8},
      {"uint8_t", VoxelType::UInt8},            {"short", VoxelType::Int16},
      {"short int", VoxelType::Int16},          {"signed short", VoxelType::Int16},
      {"signed short int", VoxelType::Int16},   {"int16", VoxelType::Int16},
      {"int16_t", VoxelType::Int16},            {"ushort", VoxelType::UInt16},
      {"unsigned short", VoxelType::UInt16},    {"unsigned short int", VoxelType::UInt16},
      {"uint16", VoxelType::UInt16},            {"uint16_t", VoxelType::UInt16},
      {"float", VoxelType::Float32}};
  const char* const kExpected = "an 8- or 16-bit integer type or float";
  const std::string& v = required(path, h, "type", kExpected);
  for (const auto& [name, type] : kTypes)
    if (lowerCase(v) == name) return type;
  throwFieldError(path, "type", kExpected, quote(v));
}

// "(1,0,0) (0,1,0) (0,0,1)" or "(x,y,z)": n vectors of 3 numbers, or
// "none" for an axis that has none (when noneAllowed); nullopt on other text.
std::optional<std::vector<std::optional<glm::dvec3>>> vectors(std::string_view text, int n, bool noneAllowed) {
  std::vector<std::optional<glm::dvec3>> out;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i == text.size()) break;
    if (int(out.size()) == n) return std::nullopt;
    if (noneAllowed && text.substr(i, 4) == "none") {
      i += 4;
      out.emplace_back();
      continue;
    }
    if (text[i] != '(') return std::nullopt;
    const std::size_t close = text.find(')', i);
    if (close == std::string_view::npos) return std::nullopt;
    std::string inner(text.substr(i + 1, close - i - 1));
    std::replace(inner.begin(), inner.end(), ',', ' ');
    const std::optional<std::vector<double>> v = parseNumbers(inner, 3);
    if (!v) return std::nullopt;
    out.emplace_back(glm::dvec3((*v)[0], (*v)[1], (*v)[2]));
    i = close + 1;
  }
  if (int(out.size()) != n) return std::nullopt;
  return out;
}

// The sign that turns each coordinate of a NRRD space into LPS: right and
// anterior are negative there. Other spaces (scanner-xyz, 3D-right-handed,
// ...) have no anatomical frame and are taken as they are.
glm::vec3 toLps(const std::string& path, const Header& h) {
  const std::string* v = h.find("space");
  if (!v) return glm::vec3(1.0f);
  static const std::pair<const char*, glm::vec3> kSpaces[] = {
      {"left-posterior-superior", {1, 1, 1}}, {"lps", {1, 1, 1}}, {"right-anterior-superior", {-1, -1, 1}},
      {"ras", {-1, -1, 1}}, {"left-anterior-superior", {1, -1, 1}}, {"las", {1, -1, 1}},
      {"scanner-xyz", {1, 1, 1}}, {"3d-right-handed", {1, 1, 1}}, {"3d-left-handed", {1, 1, 1}}};
  for (const auto& [name, sign] : kSpaces)
    if (lowerCase(*v) == name) return sign;
  throwFieldError(path, "space", "a 3D space such as left-posterior-superior or right-anterior-superior",
                  quote(*v));
}

// Spacing, direction and origin: "spacings" or the lengths of the "space
// directions" vectors give the spacing, their directions and "space
// origin" the orientation.
void geometry(const std::string& path, const Header& h, VoxelLayout& layout) {
  const glm::vec3 sign = toLps(path, h);
  if (const std::string* v = h.find("space directions")) {
    const auto axes = vectors(*v, 3, true);
    bool ok = axes.has_value();
    for (int i = 0; ok && i < 3; ++i) {
      if (!(*axes)[i]) continue;  // "none": voxel order on that axis, spacing 1
      const double length = glm::length(*(*axes)[i]);
      ok = isSpacing(length);
      if (!ok) break;
      layout.spacing[i] = float(length);
      layout.direction[i] = sign * glm::vec3(*(*axes)[i] / length);
    }
    if (!ok) throwFieldError(path, "space directions", "3 non-zero vectors such as (1,0,0)", quote(*v));
  }
  if (const std::string* v = h.find("space origin")) {
    const auto origin = vectors(*v, 1, false);
    if (!origin || !std::isfinite(glm::length((*origin)[0].value())))
      throwFieldError(path, "space origin", "a point such as (0,0,0)", quote(*v));
    layout.origin = sign * glm::vec3(*(*origin)[0]);
  }
  if (const std::string* v = h.find("spacings")) {
    const auto s = parseNumbers(*v, 3);
    bool ok = s.has_value();
    for (int i = 0; ok && i < 3; ++i) {
      const double d = std::abs((*s)[i]);
      if (std::isnan(d)) continue;  // NRRD's "unknown spacing"
      ok = isSpacing(d);
      layout.spacing[i] = float(d);
    }
    if (!ok) throwFieldError(path, "spacings", "3 non-zero numbers (or nan)", quote(*v));
  }
}

std::int64_t integerField(const std::string& path, const Header& h, const std::string& field,
                          std::int64_t min) {
  const std::string* v = h.find(field);
  if (!v) return 0;
  std::int64_t n = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), n);
  if (ec != std::errc() || end != v->data() + v->size() || n < min)
    throwFieldError(path, field, "an integer >= " + std::to_string(min), quote(*v));
  return n;
}

}  // namespace

std::shared_ptr<Texture> loadNrrd(const std::string& path, const VolumeOptions& options) {
  const std::vector<std::byte> bytes = readFileBytes(path);
  const Header h = parseHeader(path, bytes);

  VoxelLayout layout;
  const std::string& dimension = required(path, h, "dimension", "3");
  if (dimension != "3") throwFieldError(path, "dimension", "3", quote(dimension));
  layout.type = sampleType(path, h);
  const std::string& sizes = required(path, h, "sizes", "3 positive integers");
  const std::optional<glm::uvec3> size = parseSize3(sizes);
  if (!size) throwFieldError(path, "sizes", "3 positive integers", quote(sizes));
  layout.size = *size;
  geometry(path, h, layout);

  if (voxelBytes(layout.type) > 1) {
    const std::string& endian = required(path, h, "endian", "little or big");
    if (endian != "little" && endian != "big") throwFieldError(path, "endian", "little or big", quote(endian));
    layout.bigEndian = endian == "big";
  }

  const std::string& encoding = required(path, h, "encoding", "raw or gzip");
  const bool gzip = encoding == "gzip" || encoding == "gz";
  if (!gzip && encoding != "raw") throwFieldError(path, "encoding", "raw or gzip", quote(encoding));

  if (const std::string* lineSkip = h.find("line skip"); lineSkip && *lineSkip != "0")
    throwFieldError(path, "line skip", "0", quote(*lineSkip));
  // -1 ("the data is at the end") only makes sense for raw data.
  const std::int64_t byteSkip = integerField(path, h, "byte skip", gzip ? 0 : -1);

  const std::string* dataName = h.find("data file");
  const std::size_t expected = voxelDataBytes(layout, path, "sizes");
  const auto skipped = [&](std::span<const std::byte> data) {
    if (byteSkip < 0) return data.size() >= expected ? data.last(expected) : data;
    return data.subspan(std::min(data.size(), std::size_t(byteSkip)));
  };
  const std::size_t skipBytes = byteSkip > 0 ? std::size_t(byteSkip) : 0;

  if (!dataName) {
    if (lowerCase(std::filesystem::path(path).extension().string()) == ".nhdr")
      throwFieldError(path, "data file", "a file name", "nothing");
    const std::span<const std::byte> attached = std::span(bytes).subspan(h.dataStart);
    if (!gzip) return decodeVoxels(layout, skipped(attached), options, path, h.dataStart + skipBytes);
    Inflater stream(attached, path, "gzip");
    return decodeVoxelStream(layout, stream, skipBytes, options, path);
  }

  // "LIST" and "name%03d.raw 1 10 1" spread the data over several files.
  const std::string_view first = std::string_view(*dataName).substr(0, dataName->find_first_of(" \t"));
  if (first.empty() || lowerCase(first) == "list" || first.find('%') != std::string_view::npos)
    throwFieldError(path, "data file", "a single file name", quote(*dataName));
  const std::string dataFile = dataFilePath(path, "data file", *dataName, options);
  const std::string referencedAs = path + ": data file";
  if (!gzip) return decodeVoxelFile(layout, dataFile, byteSkip, options, referencedAs);
  const std::vector<std::byte> compressed = readFileBytes(dataFile, referencedAs);
  Inflater stream(compressed, dataFile, "gzip");
  return decodeVoxelStream(layout, stream, skipBytes, options, dataFile);
}

}  // namespace aura
