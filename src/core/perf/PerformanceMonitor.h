// Per-process timing and traffic log (thesis 5.2.2): a global timer per
// frame, local timers (scopes) around the important code, and the rest of
// the frame reported as "not measured". docs/performance.md.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "aura/Config.h"

namespace aura {

class PerfScope;

// One per process. BeginFrame/EndFrame bracket a frame on one thread (the
// frame thread); PerfScopes and the byte counters may be used on any thread.
//
// The rules (docs/performance.md has the CSV):
// - a scope's column gets its self time: its duration minus that of the
//   scopes nested in it on the same thread, so no time is counted twice;
// - not_measured = frame time minus the self time of every scope on the
//   frame thread (scopes nest, so this is the frame minus its top-level
//   scopes; it is never negative). Scopes on other threads run concurrently
//   with the frame thread: they get their columns but do not reduce it;
// - a scope counts in the frame open when it ends; with no frame open (set-up,
//   shutdown) it is dropped. Bytes count in the frame open when EndFrame
//   takes them: everything since the previous EndFrame;
// - one CSV row per `interval` frames: times are per-frame means over the
//   row's frames, bytes are the row's totals. Flush() writes a partial row.
//
// A disabled monitor (the default, or <Performance enabled="off">) opens no
// file, and every call, scopes included, is one test of a flag.
class PerformanceMonitor {
 public:
  using Clock = std::function<std::chrono::nanoseconds()>;  // monotonic; empty: steady_clock

  PerformanceMonitor() = default;  // disabled
  // Enabled if settings.enabled: creates (truncates) the file named by
  // settings.output with `role` for its %s (OutputPath); FileError if it
  // cannot be written.
  PerformanceMonitor(const Config::Performance& settings, const std::string& role, Clock clock = {});
  ~PerformanceMonitor();  // Flush()
  PerformanceMonitor(const PerformanceMonitor&) = delete;
  PerformanceMonitor& operator=(const PerformanceMonitor&) = delete;

  bool Enabled() const { return enabled_; }
  const std::string& Path() const { return path_; }  // "" when disabled

  // Starts the frame timer on the calling thread (the frame thread); an open
  // frame is discarded. UsageError if a scope of this monitor is open on
  // this thread.
  void BeginFrame();
  // Ends the open frame as number `frame` (nothing if none is open); writes
  // a row every `interval` frames. UsageError if called on another thread
  // than BeginFrame, or with a scope of this monitor open on it.
  void EndFrame(std::uint64_t frame);
  bool InFrame() const;

  void AddBytesSent(std::uint64_t n) {
    if (enabled_) bytesSent_.fetch_add(n, std::memory_order_relaxed);
  }
  void AddBytesReceived(std::uint64_t n) {
    if (enabled_) bytesReceived_.fetch_add(n, std::memory_order_relaxed);
  }

  // Input-to-display latency: from an input event's time to the present of
  // the first frame that applies it (the display measures it, on its own
  // clock). With it, the frame time of each frame that applied input (its
  // present minus the previous present): the unit the latency is judged in
  // is the frames the input went through, not those of the whole session
  // (docs/interactive.md). The newest kMaxLatencies of each are kept;
  // thread-safe.
  struct Latency {
    std::size_t count = 0;  // samples kept
    double medianMs = 0, p95Ms = 0;
    std::size_t frames = 0;  // input frames' times kept
    double frameMedianMs = 0;
  };
  static constexpr std::size_t kMaxLatencies = 1u << 16;
  void AddInputLatency(double ms);
  void AddInputFrame(double frameMs);
  Latency InputLatency() const;

  // Writes the row of the frames since the last row, if any, and flushes the
  // file. A write error is reported once on stderr and stops the log.
  void Flush();

  // `pattern` with its one "%s" replaced by `role` and "%%" by "%".
  static std::string OutputPath(const std::string& pattern, const std::string& role);

 private:
  friend class PerfScope;
  std::chrono::nanoseconds now() const;
  void record(std::string_view phase, std::int64_t step, std::int64_t selfNs);
  std::size_t column(std::string_view name);  // under mutex_
  void checkNoOpenScope(const char* function) const;
  void writeRow();       // under mutex_
  void writeHeader();    // under mutex_: (re)writes the file's header for the current columns
  void fail(const std::string& what);

  bool enabled_ = false;
  std::string path_;
  unsigned interval_ = 1;
  Clock clock_;

  mutable std::mutex mutex_;
  std::ofstream out_;
  bool failed_ = false;
  std::vector<std::string> phases_;                         // column order: first seen
  std::map<std::string, std::size_t, std::less<>> index_;   // phase -> column
  std::size_t headerColumns_ = 0;                           // phases in the header on disk
  std::size_t dataRows_ = 0;                                // rows on disk below the header

  // The open frame.
  bool inFrame_ = false;
  std::thread::id frameThread_;
  std::chrono::nanoseconds frameStart_{0};
  std::vector<std::int64_t> frameNs_;  // by column
  std::int64_t frameMeasuredNs_ = 0;

  // The row being accumulated.
  unsigned rowFrames_ = 0;
  std::uint64_t rowLastFrame_ = 0;
  std::int64_t rowFrameNs_ = 0, rowNotMeasuredNs_ = 0;
  std::vector<std::int64_t> rowNs_;  // by column
  std::uint64_t rowBytesSent_ = 0, rowBytesReceived_ = 0;

  std::atomic<std::uint64_t> bytesSent_{0}, bytesReceived_{0};
  // Under mutex_: rings of kMaxLatencies.
  struct Ring {
    std::vector<double> values;
    std::size_t next = 0;
    void Add(double v);
  };
  Ring latencies_, inputFrames_;
};

// Times the enclosing block as `phase` (a name that outlives the scope; it
// becomes the CSV column "<phase>_ms"). With a step, the column is
// "step<step>_<phase>_ms". A null or disabled monitor: no clock read, no
// allocation. Nestable; see PerformanceMonitor for how nested time counts.
class PerfScope {
 public:
  PerfScope(PerformanceMonitor* monitor, std::string_view phase) : PerfScope(monitor, phase, -1) {}
  PerfScope(PerformanceMonitor* monitor, std::string_view phase, std::int64_t step) {
    if (monitor && monitor->enabled_) start(monitor, phase, step);
  }
  ~PerfScope() {
    if (monitor_) stop();
  }
  PerfScope(const PerfScope&) = delete;
  PerfScope& operator=(const PerfScope&) = delete;

 private:
  friend class PerformanceMonitor;
  void start(PerformanceMonitor* monitor, std::string_view phase, std::int64_t step);
  void stop();

  PerformanceMonitor* monitor_ = nullptr;  // null: not timing
  std::string_view phase_;
  std::int64_t step_ = -1;
  std::chrono::nanoseconds start_{0};
  std::int64_t nestedNs_ = 0;
  PerfScope* outer_ = nullptr;  // the enclosing timing scope on this thread, of any monitor
};

}  // namespace aura
