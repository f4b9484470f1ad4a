#include "core/io/Inflater.h"

#include <algorithm>
#include <climits>
#include <vector>

#include "aura/Error.h"
#include "core/io/FieldText.h"

namespace aura {

Inflater::Inflater(std::span<const std::byte> in, std::string file, std::string kind)
    : in_(in), file_(std::move(file)), kind_(std::move(kind)) {
  // 15 + 32: the largest window, with zlib or gzip header detected automatically.
  if (inflateInit2(&zs_, 15 + 32) != Z_OK) throw FileError(file_ + ": " + kind_ + ": cannot start zlib");
}

Inflater::~Inflater() { inflateEnd(&zs_); }

std::size_t Inflater::read(std::span<std::byte> out) {
  std::size_t outPos = 0;
  while (outPos < out.size() && !end_) {
    const uInt inChunk = uInt(std::min<std::size_t>(in_.size() - inPos_, UINT_MAX));
    const uInt outChunk = uInt(std::min<std::size_t>(out.size() - outPos, UINT_MAX));
    zs_.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in_.data() + inPos_));
    zs_.avail_in = inChunk;
    zs_.next_out = reinterpret_cast<Bytef*>(out.data() + outPos);
    zs_.avail_out = outChunk;
    const int rc = inflate(&zs_, Z_NO_FLUSH);
    inPos_ += inChunk - zs_.avail_in;
    outPos += outChunk - zs_.avail_out;
    if (rc == Z_STREAM_END) {
      // gzip allows several members back to back (e.g. from cat a.gz b.gz).
      const bool another = in_.size() - inPos_ >= 2 && in_[inPos_] == std::byte{0x1f} &&
                           in_[inPos_ + 1] == std::byte{0x8b};
      if (another)
        inflateReset(&zs_);
      else
        end_ = true;
    } else if (rc == Z_OK || rc == Z_BUF_ERROR) {
      // inflate gives all the output it can: room left over with all input
      // used means the stream ends early.
      if (inPos_ == in_.size() && zs_.avail_out > 0)
        throwFieldError(file_, kind_, "a complete " + kind_ + " stream", "a truncated stream");
    } else {
      throwFieldError(file_, kind_, "a complete " + kind_ + " stream",
                      std::string("corrupt data (") + (zs_.msg ? zs_.msg : "zlib error " + std::to_string(rc)) + ")");
    }
  }
  outTotal_ += outPos;
  return outPos;
}

void Inflater::restart() {
  inflateReset(&zs_);
  inPos_ = 0;
  outTotal_ = 0;
  end_ = false;
}

std::size_t Inflater::skip(std::size_t n) {
  std::vector<std::byte> scratch(std::min<std::size_t>(n, 1 << 16));
  std::size_t skipped = 0;
  while (skipped < n) {
    const std::size_t want = std::min(n - skipped, scratch.size());
    const std::size_t got = read(std::span(scratch).first(want));
    skipped += got;
    if (got < want) break;
  }
  return skipped;
}

}  // namespace aura
