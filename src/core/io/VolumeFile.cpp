#include "core/io/VolumeFile.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "aura/Error.h"
#include "core/io/FieldText.h"

namespace aura {
namespace {

[[noreturn]] void throwCannotOpen(const std::string& file, const std::string& referencedAs,
                                  const std::string& reason) {
  if (referencedAs.empty()) throw FileError(file + ": cannot open: " + reason);
  throw FileError(referencedAs + ": cannot open \"" + file + "\": " + reason);
}

}  // namespace

std::ifstream openVolumeFile(const std::string& file, const std::string& referencedAs) {
  // Checked before opening, as opening a FIFO waits for a writer.
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(file, ec);
  if (std::filesystem::is_directory(status)) throwCannotOpen(file, referencedAs, "is a directory");
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throwCannotOpen(file, referencedAs, "not a regular file");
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

std::string dataFilePath(const std::string& header, const std::string& field, const std::string& name,
                         const VolumeOptions& options) {
  namespace fs = std::filesystem;
  const fs::path p(name);
  const fs::path dir = fs::path(header).parent_path();
  const std::string path = p.is_absolute() || dir.empty() ? name : (dir / p).string();
  if (options.allowDataOutsideHeaderFolder) return path;
  // Where the name really leads (links resolved) must lie inside the folder.
  std::error_code ec;
  const fs::path folder = fs::weakly_canonical(dir.empty() ? fs::path(".") : dir, ec);
  const fs::path target = ec ? fs::path() : fs::weakly_canonical(path, ec);
  const fs::path inside = ec ? fs::path() : target.lexically_relative(folder);
  if (p.is_absolute() || inside.empty() || *inside.begin() == "..")
    throwFieldError(header, field, "a file in the header's folder",
                    quote(name) + " (set VolumeOptions::allowDataOutsideHeaderFolder to allow it)");
  return path;
}

}  // namespace aura
