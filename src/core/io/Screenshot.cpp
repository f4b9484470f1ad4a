#include "core/io/Screenshot.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "aura/Error.h"

namespace aura {

std::string WriteScreenshot(const Image& image, const std::string& outputPattern, std::uint64_t frame) {
  char name[64];
  std::snprintf(name, sizeof name, "screenshot_%04llu.png", static_cast<unsigned long long>(frame));
  const std::filesystem::path folder = std::filesystem::path(outputPattern).parent_path();
  const std::string path = (folder / name).string();
  try {
    // Also where no frame was written (a window, no --out): the folder may be new.
    std::error_code error;
    if (!folder.empty()) std::filesystem::create_directories(folder, error);
    if (error) throw FileError(folder.string() + ": cannot create the folder for screenshots: " + error.message());
    image.WritePng(path);
    return "screenshot: " + path;
  } catch (const FileError& e) {
    return std::string("screenshot: ") + e.what();
  }
}

}  // namespace aura
