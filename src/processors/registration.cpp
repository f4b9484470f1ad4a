#include "processors/registration.h"

#include "aura/sdk/Processor.h"
#include "processors/OpenGLProcessor.h"
#include "processors/PresentProcessor.h"

namespace aura {

void RegisterBuiltinProcessors(ProcessorRegistry& registry) {
  registry.add<OpenGLProcessor>("opengl");
  registry.add<PresentProcessor>("present");
}

}  // namespace aura
