#include "core/io/VolumeFile.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "aura/Error.h"

namespace aura {
namespace {

[[noreturn]] void throwCannotOpen(const std::string& file, const std::string& referencedAs,
                                  const std::string& reason) {
  if (referencedAs.empty()) throw FileError(file + ": cannot open: " + reason);
  throw FileError(referencedAs + ": cannot open \"" + file + "\": " + reason);
}

}  // namespace

std::ifstream openVolumeFile(const std::string& file, const std::string& referencedAs) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throwCannotOpen(file, referencedAs, "is a directory");
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) throwCannotOpen(file, referencedAs, errno != 0 ? std::strerror(errno) : "unknown error");
  return in;
}

void readRange(std::ifstream& in, const std::string& file, std::size_t offset, std::span<std::byte> out) {
  in.seekg(std::streamoff(offset));
  errno = 0;
  if (!in.read(reinterpret_cast<char*>(out.data()), std::streamsize(out.size())))
    throw FileError(file + ": cannot read: " + (errno != 0 ? std::strerror(errno) : "read failed"));
}

std::size_t fileSize(std::ifstream& in) {
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  return size < 0 ? 0 : std::size_t(size);
}

std::vector<std::byte> readFileBytes(const std::string& file, const std::string& referencedAs) {
  std::ifstream in = openVolumeFile(file, referencedAs);
  std::vector<std::byte> bytes(fileSize(in));
  readRange(in, file, 0, bytes);
  return bytes;
}

std::string siblingPath(const std::string& header, const std::string& name) {
  const std::filesystem::path p(name);
  if (p.is_absolute()) return name;
  const std::filesystem::path dir = std::filesystem::path(header).parent_path();
  return dir.empty() ? name : (dir / p).string();
}

}  // namespace aura
