#include "core/runtime/BuiltinModules.h"

namespace aura {
namespace {

// A function-local static: static initialisers of other files may run first.
std::vector<BuiltinModule>& modules() {
  static std::vector<BuiltinModule> all;
  return all;
}

}  // namespace

bool AddBuiltinModule(BuiltinModule module) {
  modules().push_back(std::move(module));
  return true;
}

const std::vector<BuiltinModule>& BuiltinModules() { return modules(); }

}  // namespace aura
