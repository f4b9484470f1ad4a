// The display's input-to-display latency (docs/interactive.md).
#pragma once

#include <cstdint>
#include <map>
#include <vector>

namespace aura {

class PerformanceMonitor;

// The master names the display's events that each frame applies
// (FrameInput); the display presents frames. An event's latency ends at
// its frame's present, whichever of the two the display learns first. Each
// such frame's time (its present minus the previous present) goes beside
// it: the latency is judged in the frames the input went through, not in
// those of the whole session, which include idle ones (no input to handle)
// that run faster. Times are InputClock() seconds.
class LatencyLog {
 public:
  // Frames whose input times, or present times, are kept.
  static constexpr std::size_t kMaxFrames = 64;

  explicit LatencyLog(PerformanceMonitor& performance) : performance_(performance) {}

  // The times of the display's events that `frame` applies.
  void Applies(std::uint64_t frame, std::vector<double> times);
  // `frame` was presented at `shownAt`.
  void Presented(std::uint64_t frame, double shownAt);

 private:
  struct Shown {
    double at = 0;
    double frameMs = 0;  // 0: no present before it
  };
  void record(const std::vector<double>& times, const Shown& shown);

  PerformanceMonitor& performance_;
  std::map<std::uint64_t, std::vector<double>> inputOf_;  // frames not presented yet
  std::map<std::uint64_t, Shown> shown_;                  // the newest presented frames
  std::uint64_t nextFrame_ = 0;                           // after the newest presented frame
  double lastShownAt_ = -1;                               // none yet
};

}  // namespace aura
