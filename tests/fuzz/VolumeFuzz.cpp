// The volume readers (MetaImage, NRRD, NIfTI, gzip NIfTI, raw) on any file,
// through a scratch folder of the process. The first byte picks the reader
// (bits 0-2) and a window/level (bit 3); the next two are the header's
// length h: the file is the h bytes after them, and the rest is data.raw
// beside it, for headers that name a data file. A raw file is all of it
// (its first h bytes a header to skip); its type and byte order come from
// the first byte's bits 4-6 and 7, its size from the header's first bytes.
// Every load is a texture or a FileError naming the file; a texture holds
// the bytes of its size, its spacing is positive, its value range finite.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "aura/Volume.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

// Made at the first input, removed when the process exits.
struct Folder {
  std::string path;
  Folder() {
    char name[] = "/tmp/aura-volume-fuzz-XXXXXX";
    check(mkdtemp(name) != nullptr);
    path = name;
  }
  ~Folder() { std::filesystem::remove_all(path); }
};

const std::string& folder() {
  static const Folder f;
  return f.path;
}

void write(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  check(bool(out));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  static const char* const kNames[] = {"volume.mha", "volume.mhd", "volume.nrrd", "volume.nhdr",
                                       "volume.nii", "volume.nii.gz", "volume.raw", "volume.raw"};
  const std::string path = folder() + "/" + kNames[data[0] & 7];
  const std::size_t h = std::min<std::size_t>(data[1] | std::size_t(data[2]) << 8, size - 3);
  const std::uint8_t* header = data + 3;
  const bool raw = (data[0] & 7) >= 6;
  write(path, header, raw ? size - 3 : h);  // a raw file: its header bytes, then its voxels
  write(folder() + "/data.raw", header + h, size - 3 - h);

  aura::VolumeOptions options;
  if (data[0] & 8) options.window = glm::vec2(100.0f, 50.0f);
  if (raw && h >= 3) {
    options.rawSize = glm::uvec3(header[0] % 9, header[1] % 9, header[2] % 9);
    static const char* const kTypes[] = {"int8", "uint8", "int16", "uint16", "float32", "float64"};
    options.rawType = kTypes[((data[0] >> 4) & 7) % 6];
    options.rawBigEndian = data[0] & 0x80;
    options.rawHeaderBytes = h;
  }
  std::shared_ptr<aura::Texture> t;
  try {
    t = aura::LoadTexture(path, options);
  } catch (const aura::FileError& e) {
    check(std::string(e.what()).starts_with(folder() + "/"));
    return 0;
  }
  check(t->Dimension() == 3 && t->SizeX() > 0 && t->SizeY() > 0 && t->SizeZ() > 0);
  const auto bytes = aura::Texture::DataSize(t->GetFormat(), t->SizeX(), t->SizeY(), t->SizeZ());
  check(bytes && *bytes == t->Data().size());
  const glm::vec3 s = t->Spacing();
  check(s.x > 0.0f && s.y > 0.0f && s.z > 0.0f && std::isfinite(s.x + s.y + s.z));
  check(std::isfinite(t->ValueRange().x) && std::isfinite(t->ValueRange().y));
  return 0;
}
