#include "displayserver/LatencyLog.h"

#include <algorithm>

#include "core/perf/PerformanceMonitor.h"

namespace aura {

void LatencyLog::Applies(std::uint64_t frame, std::vector<double> times) {
  if (const auto shown = shown_.find(frame); shown != shown_.end()) return record(times, shown->second);
  if (frame < nextFrame_) return;  // presented so long ago it was forgotten: no honest figure
  inputOf_[frame] = std::move(times);
  if (inputOf_.size() > kMaxFrames) inputOf_.erase(inputOf_.begin());
}

void LatencyLog::Presented(std::uint64_t frame, double shownAt) {
  const Shown shown{shownAt, lastShownAt_ < 0 ? 0 : 1000.0 * (shownAt - lastShownAt_)};
  lastShownAt_ = shownAt;
  nextFrame_ = std::max(nextFrame_, frame + 1);
  if (const auto input = inputOf_.find(frame); input != inputOf_.end()) {
    record(input->second, shown);
    inputOf_.erase(input);
  }
  shown_[frame] = shown;
  if (shown_.size() > kMaxFrames) shown_.erase(shown_.begin());
}

void LatencyLog::record(const std::vector<double>& times, const Shown& shown) {
  if (times.empty()) return;
  for (const double t : times) performance_.AddInputLatency(1000.0 * (shown.at - t));
  if (shown.frameMs > 0) performance_.AddInputFrame(shown.frameMs);
}

}  // namespace aura
