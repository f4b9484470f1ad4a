# base/: what every layer uses: the error types (aura/Error.h), the Image
# pixel buffer (aura/Image.h; PNG files are io/), byte readers and writers
# (Bytes.h), host:port addresses (aura/Endpoint.h) and the allocator
# tuning of the long-running processes, LZ4 blocks (Lz4.h) for the
# pixel messages, and BackgroundJob, one job at a time on a thread.
# may include: (nothing)
target_sources(aura PRIVATE Error.cpp Image.cpp Endpoint.cpp Allocator.cpp Lz4.cpp BackgroundJob.cpp)
