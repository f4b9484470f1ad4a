#include "core/compositing/LinkModel.h"

#include <algorithm>
#include <chrono>

#include "core/base/Lz4.h"

namespace aura {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Smooths a speed over messages: one slow compression (a preempted thread)
// moves the estimate by a quarter.
void smooth(std::optional<double>& estimate, double sample) {
  estimate = estimate ? 0.75 * *estimate + 0.25 * sample : sample;
}

// The median of the samples taken (0 if none); the upper one of an even count.
double median(const std::array<double, LinkModel::kRateWindow>& rates) {
  std::array<double, LinkModel::kRateWindow> taken{};
  const auto end = std::copy_if(rates.begin(), rates.end(), taken.begin(), [](double r) { return r > 0; });
  const auto count = std::size_t(end - taken.begin());
  if (count == 0) return 0;
  std::nth_element(taken.begin(), taken.begin() + count / 2, end);
  return taken[count / 2];
}

}  // namespace

bool LinkModel::ShouldCompress(int link, std::size_t bytes, std::optional<double> rate) {
  Link& l = links_[link];
  if (rate && *rate > 0 && l.lastBytes >= sampleBytes_) {
    l.rates[l.next] = *rate;
    l.next = (l.next + 1) % kRateWindow;
  }
  l.lastBytes = bytes;
  const double r = median(l.rates);
  if (r <= 0 || bytes == 0) return false;
  if (!l.ratio || !compressSpeed_ || ++l.sinceProbe >= kProbeEvery) return true;
  const double b = double(bytes);
  const double decompress = decompressSpeed_.value_or(*compressSpeed_);
  const double dense = b / r;
  const double compressed = b / *compressSpeed_ + *l.ratio * b / r + b / decompress;
  return compressed < dense;
}

std::vector<std::byte> LinkModel::Compress(int link, std::span<const std::byte> bytes, std::size_t spareCapacity) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::byte> compressed = Lz4Compress(bytes, spareCapacity);
  Compressed(link, bytes.size(), compressed.size(), secondsSince(start));
  return compressed;
}

std::vector<std::byte> LinkModel::Decompress(std::span<const std::byte> compressed, std::size_t maxBytes,
                                             const std::string& what) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::byte> bytes = Lz4Decompress(compressed, maxBytes, what);
  Decompressed(bytes.size(), secondsSince(start));
  return bytes;
}

void LinkModel::Compressed(int link, std::size_t in, std::size_t out, double seconds) {
  if (in == 0) return;
  Link& l = links_[link];
  l.ratio = double(out) / double(in);
  l.lastBytes = std::min(in, out);  // the smaller goes out
  l.sinceProbe = 0;
  smooth(compressSpeed_, double(in) / std::max(seconds, 1e-7));
}

void LinkModel::Decompressed(std::size_t out, double seconds) {
  if (out > 0) smooth(decompressSpeed_, double(out) / std::max(seconds, 1e-7));
}

std::optional<double> LinkModel::Rate(int link) const {
  const auto it = links_.find(link);
  const double r = it == links_.end() ? 0 : median(it->second.rates);
  return r > 0 ? std::optional(r) : std::nullopt;
}

std::optional<double> LinkModel::Ratio(int link) const {
  const auto it = links_.find(link);
  return it == links_.end() ? std::nullopt : it->second.ratio;
}

}  // namespace aura
