#include "core/base/Lz4.h"

#include <lz4.h>

#include <limits>

#include "aura/Error.h"
#include "core/base/Bytes.h"

namespace aura {

std::vector<std::byte> Lz4Compress(std::span<const std::byte> bytes, std::size_t spareCapacity) {
  AURA_ASSERT(bytes.size() < std::size_t(LZ4_MAX_INPUT_SIZE),
              "aura::Lz4Compress(): " + std::to_string(bytes.size()) + " bytes, more than an LZ4 block holds");
  const int size = int(bytes.size());
  const int bound = LZ4_compressBound(size);
  std::vector<std::byte> out;
  out.reserve(kLz4HeaderBytes + std::size_t(bound) + spareCapacity);
  out.resize(kLz4HeaderBytes + std::size_t(bound));
  for (std::size_t i = 0; i < kLz4HeaderBytes; ++i) out[i] = std::byte(std::uint32_t(size) >> (8 * i));
  const int written = LZ4_compress_default(reinterpret_cast<const char*>(bytes.data()),
                                           reinterpret_cast<char*>(out.data() + kLz4HeaderBytes), size, bound);
  AURA_ASSERT(written > 0, "aura::Lz4Compress(): LZ4_compress_default failed");
  out.resize(kLz4HeaderBytes + std::size_t(written));
  return out;
}

std::vector<std::byte> Lz4Decompress(std::span<const std::byte> compressed, std::size_t maxBytes,
                                     const std::string& what) {
  if (compressed.size() < kLz4HeaderBytes)
    throw DecodeError(what + ": " + std::to_string(compressed.size()) + " bytes, shorter than the " +
                      std::to_string(kLz4HeaderBytes) + "-byte LZ4 size");
  std::size_t size = 0;
  for (std::size_t i = 0; i < kLz4HeaderBytes; ++i) size |= std::size_t(compressed[i]) << (8 * i);
  if (size > maxBytes || size >= std::size_t(LZ4_MAX_INPUT_SIZE))
    throw DecodeError(what + ": LZ4 size " + std::to_string(size) + " above the " + std::to_string(maxBytes) +
                      " bytes expected at most");
  std::vector<std::byte> out(size);
  const std::span<const std::byte> block = compressed.subspan(kLz4HeaderBytes);
  if (block.size() > std::size_t(std::numeric_limits<int>::max()))
    throw DecodeError(what + ": LZ4 block of " + std::to_string(block.size()) + " bytes");
  const int got = LZ4_decompress_safe(reinterpret_cast<const char*>(block.data()), reinterpret_cast<char*>(out.data()),
                                      int(block.size()), int(size));
  if (got != int(size))
    throw DecodeError(what + ": the LZ4 block " +
                      (got < 0 ? std::string("is malformed") : "holds " + std::to_string(got) + " bytes") +
                      ", expected " + std::to_string(size));
  return out;
}

}  // namespace aura
