// The one place where built-in processors register their names.
#pragma once

namespace aura {

class ProcessorRegistry;

void RegisterBuiltinProcessors(ProcessorRegistry& registry);

}  // namespace aura
