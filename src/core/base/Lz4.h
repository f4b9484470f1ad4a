// LZ4 blocks for the pixel messages on slow links (SortLast compress="lz4",
// docs/compositing/sparse.md): u32 little-endian size of the original
// bytes, then one LZ4 block of them (liblz4's block format).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace aura {

inline constexpr std::size_t kLz4HeaderBytes = 4;

// `bytes` as a size and an LZ4 block, with `spareCapacity` bytes reserved
// past the end (as PackRegion's). UsageError for 2 GiB or more.
std::vector<std::byte> Lz4Compress(std::span<const std::byte> bytes, std::size_t spareCapacity = 0);
// The original bytes. DecodeError "<what>: ..." if the declared size is above
// `maxBytes` (checked before anything is allocated) or the block does not
// decompress to exactly that size.
std::vector<std::byte> Lz4Decompress(std::span<const std::byte> compressed, std::size_t maxBytes,
                                     const std::string& what);

}  // namespace aura
