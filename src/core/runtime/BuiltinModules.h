// The modules built into libaura (the processors of src/processors/) register
// themselves, from a static initialiser in their own init file, the way an
// OSPRay module's init registers its types; each Environment then runs every
// module's init on its processor registry. So the core names no processor.
#pragma once

#include <string>
#include <vector>

namespace aura {

class ProcessorRegistry;

struct BuiltinModule {
  void (*init)(ProcessorRegistry& registry);
  // The chain of a process whose aura.cfg has no <Viewport type="default">;
  // empty: the module offers none.
  std::vector<std::string> defaultChain;
};

// Adds a module (call it once, from a static initialiser); returns true so
// that it can initialise a constant.
bool AddBuiltinModule(BuiltinModule module);
const std::vector<BuiltinModule>& BuiltinModules();

}  // namespace aura
