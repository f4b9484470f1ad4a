# perf/: the PerformanceMonitor: per-frame and per-scope timers and byte
# counters, written as CSV (docs/performance.md).
# may include: base config
target_sources(aura PRIVATE PerformanceMonitor.cpp)
