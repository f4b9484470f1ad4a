#include "core/base/Allocator.h"

#include <malloc.h>

namespace aura {

void KeepFrameBuffersMapped() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace aura
