// Internal to the volume loaders: inflating the zlib and gzip streams of
// compressed volumes.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include <zlib.h>

namespace aura {

// Inflates a zlib or gzip stream (detected from its header; gzip members
// back to back are one stream) piece by piece, so that voxels can go
// straight into the texture. Corrupt or truncated input throws "<file>:
// <kind>: expected a complete <kind> stream, got corrupt data (<zlib's
// reason>)" or "..., got a truncated stream".
class Inflater {
 public:
  Inflater(std::span<const std::byte> in, std::string file, std::string kind);
  ~Inflater();
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  // Fills out as far as the stream goes: fewer bytes only at its end.
  std::size_t read(std::span<std::byte> out);
  // Reads and drops up to n bytes; returns how many there were.
  std::size_t skip(std::size_t n);
  // Back to the start of the stream, as if just constructed.
  void restart();
  std::size_t inputBytes() const { return in_.size(); }
  std::size_t outputBytes() const { return outTotal_; }  // read or skipped so far

 private:
  std::span<const std::byte> in_;
  std::string file_, kind_;
  z_stream zs_{};
  std::size_t inPos_ = 0;
  std::size_t outTotal_ = 0;
  bool end_ = false;
};

}  // namespace aura
