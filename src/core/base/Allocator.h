// Process-wide allocator settings for programs that move whole frames.
#pragma once

namespace aura {

// glibc serves blocks above its mmap threshold (128 KiB to 32 MiB, adapting)
// with mmap and gives them back with munmap on free, so every frame's
// image, message and tile buffers page-fault in afresh: the IceT
// comparison measured normal-mode compositing at 24 ms instead of 0.56 ms
// for 512x512 on 2 ranks. This keeps blocks up to 1 GiB on the heap and
// the freed memory in the process, so the next frame reuses it.
void KeepFrameBuffersMapped();

}  // namespace aura
