#include "processors/registration.h"

#include "aura/sdk/Processor.h"
#include "processors/ForwardProcessor.h"
#include "processors/OpenGLProcessor.h"
#include "processors/PresentProcessor.h"
#include "processors/ReceiveProcessor.h"
#include "processors/SendBufferProcessor.h"
#include "processors/SortLastProcessor.h"
#include "processors/TransmitProcessor.h"

namespace aura {

void RegisterBuiltinProcessors(ProcessorRegistry& registry) {
  registry.add<OpenGLProcessor>("opengl");
  registry.add<PresentProcessor>("present");
  registry.add<TransmitProcessor>("transmit");
  registry.add<ReceiveProcessor>("receive");
  registry.add<ForwardProcessor>("forward");
  registry.add<SortLastProcessor>("sort_last");
  registry.add<SendBufferProcessor>("send_buffer");
}

}  // namespace aura
