// The built-in processors' module init: it registers every processor of
// this folder, and the chain of a process without a default viewport.
// libaura runs it when it is loaded; the core never names a processor.
#include "aura/sdk/Processor.h"
#include "core/runtime/BuiltinModules.h"
#include "processors/ForwardProcessor.h"
#include "processors/OpenGLProcessor.h"
#include "processors/PresentProcessor.h"
#include "processors/ReceiveProcessor.h"
#include "processors/SendBufferProcessor.h"
#include "processors/SortLastProcessor.h"
#include "processors/TransmitProcessor.h"

namespace aura {
namespace {

void registerProcessors(ProcessorRegistry& registry) {
  registry.add<OpenGLProcessor>("opengl");
  registry.add<PresentProcessor>("present");
  registry.add<TransmitProcessor>("transmit");
  registry.add<ReceiveProcessor>("receive");
  registry.add<ForwardProcessor>("forward");
  registry.add<SortLastProcessor>("sort_last");
  registry.add<SendBufferProcessor>("send_buffer");
}

// Render, then show or write.
[[maybe_unused]] const bool kRegistered = AddBuiltinModule({&registerProcessors, {"opengl", "present"}});

}  // namespace
}  // namespace aura
