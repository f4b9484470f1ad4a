// SortLast compress="auto": whether LZ4 pays for a message on a link. Per
// message it weighs sending the bytes as they are against compressing them,
// sending the smaller bytes and decompressing them, from the link's measured
// rate and what this process measured compressing (docs/compositing/sparse.md).
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace aura {

// One per process and session, kept across frames; one thread at a time.
// A link is a peer rank, or kDisplayLink. The rate is the link's bytes per
// second as the kernel measured it (Communicator::LinkRate,
// net::Connection::DeliveryRate); an unknown rate compresses nothing. The
// kernel's samples scatter (1.6 to 62 MB/s on a 100 Mbit/s link) and read
// far too high after a small message (a shaper lets a short burst through
// at line rate), so a sample counts only after a message of at least
// kSampleBytes went out, and the link's rate is the median of its last
// kRateWindow samples. A link's first message with a rate, and every
// kProbeEvery-th message after its last compressed one, are compressed
// anyway, to learn (and refresh) the ratio. The receiver's decompression is
// taken to be as fast as this process's.
class LinkModel {
 public:
  static constexpr int kDisplayLink = -1;
  static constexpr std::size_t kRateWindow = 8;
  static constexpr std::size_t kSampleBytes = 64 << 10;
  static constexpr int kProbeEvery = 16;

  // `sampleBytes`: kSampleBytes, or less for tests with small images.
  explicit LinkModel(std::size_t sampleBytes = kSampleBytes) : sampleBytes_(sampleBytes) {}

  // Whether to compress `bytes` for `link`; counts the message.
  bool ShouldCompress(int link, std::size_t bytes, std::optional<double> rate);
  // Lz4Compress / Lz4Decompress (core/base/Lz4.h: the same arguments, bytes
  // and errors), timed and told to Compressed / Decompressed.
  std::vector<std::byte> Compress(int link, std::span<const std::byte> bytes, std::size_t spareCapacity = 0);
  std::vector<std::byte> Decompress(std::span<const std::byte> compressed, std::size_t maxBytes,
                                    const std::string& what);
  // What compressing `in` bytes for `link` gave and took.
  void Compressed(int link, std::size_t in, std::size_t out, double seconds);
  // What decompressing to `out` bytes took, here.
  void Decompressed(std::size_t out, double seconds);

  // The estimates, for reports and tests: nothing until measured.
  std::optional<double> Rate(int link) const;
  std::optional<double> Ratio(int link) const;
  std::optional<double> CompressSpeed() const { return compressSpeed_; }
  std::optional<double> DecompressSpeed() const { return decompressSpeed_; }

 private:
  struct Link {
    std::array<double, kRateWindow> rates{};  // the last samples, 0: none
    std::size_t next = 0;
    std::size_t lastBytes = 0;                // the message the kernel's next sample follows
    std::optional<double> ratio;              // compressed / dense bytes, last probe
    int sinceProbe = 0;
  };
  std::size_t sampleBytes_;
  std::map<int, Link> links_;
  std::optional<double> compressSpeed_;    // dense bytes per second, smoothed
  std::optional<double> decompressSpeed_;  // dense bytes per second, smoothed
};

}  // namespace aura
