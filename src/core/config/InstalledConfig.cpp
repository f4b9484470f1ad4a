// The installed default aura.cfg, found next to libaura itself rather than
// at a path compiled in: an installed prefix can move, and an application
// built out of tree still finds the aura.cfg of the libaura it runs with.
#include <dlfcn.h>

#include <filesystem>
#include <string>

#include "aura/Config.h"

namespace aura {

std::string InstalledConfigPath() {
  static const char anchor = 0;  // any object of this library gives its file
  Dl_info info{};
  if (dladdr(&anchor, &info) == 0 || info.dli_fname == nullptr) return "aura.cfg";
  std::error_code ec;
  std::filesystem::path library = std::filesystem::canonical(info.dli_fname, ec);
  if (ec) library = info.dli_fname;
  // AURA_DATA_FROM_LIB: the share/aura folder relative to the library's
  // folder, the same in the build tree as in the installed prefix.
  return (library.parent_path() / AURA_DATA_FROM_LIB / "aura.cfg").lexically_normal().string();
}

std::string DefaultConfigSearch() {
  return "$AURA_CONFIG, else ./config/aura.cfg, else " + InstalledConfigPath();
}

}  // namespace aura
