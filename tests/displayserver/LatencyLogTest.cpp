// The display's latency log: each event's latency ends at the present of the
// frame the master says applies it, whether the master's FrameInput comes
// before or after that present, and each such frame's present-to-present
// time is kept beside it (idle frames' are not).
#include "displayserver/LatencyLog.h"

#include <gtest/gtest.h>

#include "aura/Config.h"
#include "core/perf/PerformanceMonitor.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

PerformanceMonitor monitorFor(const std::string& test) {
  Config::Performance p;
  p.enabled = true;
  p.output = test::TempDir("LatencyLog" + test) + "/perf-%s.csv";
  return PerformanceMonitor(p, "display");
}

TEST(LatencyLog, eventsEndAtTheirFramesPresentAndItsFrameTimeIsKept) {
  PerformanceMonitor monitor = monitorFor("Frames");
  LatencyLog log(monitor);
  log.Presented(0, 10.0);                // idle: no input, its time is not kept
  log.Applies(1, {10.05, 10.15});        // known before the present
  log.Presented(1, 10.2);                // 200 ms after frame 0
  log.Presented(2, 10.3);                // idle again
  log.Presented(3, 10.6);                // 300 ms after frame 2
  log.Applies(3, {10.35});               // known only after the present
  const PerformanceMonitor::Latency l = monitor.InputLatency();
  EXPECT_EQ(l.count, 3u);                // 150, 50 and 250 ms
  EXPECT_NEAR(l.medianMs, 150.0, 1e-6);
  EXPECT_NEAR(l.p95Ms, 250.0, 1e-6);
  EXPECT_EQ(l.frames, 2u);               // frames 1 and 3: 200 and 300 ms
  EXPECT_NEAR(l.frameMedianMs, 200.0, 1e-6);
}

TEST(LatencyLog, theFirstFramesInputHasALatencyButNoFrameTime) {
  PerformanceMonitor monitor = monitorFor("First");
  LatencyLog log(monitor);
  log.Applies(0, {4.9});
  log.Presented(0, 5.0);  // nothing presented before it: no frame time to judge by
  const PerformanceMonitor::Latency l = monitor.InputLatency();
  EXPECT_EQ(l.count, 1u);
  EXPECT_NEAR(l.medianMs, 100.0, 1e-6);
  EXPECT_EQ(l.frames, 0u);
}

TEST(LatencyLog, inputOfAFrameForgottenLongAgoIsNotCounted) {
  PerformanceMonitor monitor = monitorFor("Forgotten");
  LatencyLog log(monitor);
  for (std::uint64_t f = 0; f <= LatencyLog::kMaxFrames + 1; ++f) log.Presented(f, 1.0 + 0.1 * double(f));
  log.Applies(0, {0.5});  // its present time is gone: no honest figure
  log.Applies(LatencyLog::kMaxFrames + 1, {});  // a frame with no events adds nothing either
  EXPECT_EQ(monitor.InputLatency().count, 0u);
  EXPECT_EQ(monitor.InputLatency().frames, 0u);
}

}  // namespace
}  // namespace aura
