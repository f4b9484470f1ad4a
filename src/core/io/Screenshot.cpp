#include "core/io/Screenshot.h"

#include <cstdio>
#include <filesystem>

#include "aura/Error.h"

namespace aura {

std::string WriteScreenshot(const Image& image, const std::string& outputPattern, std::uint64_t frame) {
  char name[64];
  std::snprintf(name, sizeof name, "screenshot_%04llu.png", static_cast<unsigned long long>(frame));
  const std::string path = (std::filesystem::path(outputPattern).parent_path() / name).string();
  try {
    image.WritePng(path);
    return "screenshot: " + path;
  } catch (const FileError& e) {
    return std::string("screenshot: ") + e.what();
  }
}

}  // namespace aura
