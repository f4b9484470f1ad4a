#include "core/perf/PerformanceMonitor.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <system_error>

#include "aura/Error.h"

namespace aura {
namespace {

// The innermost timing scope of this thread, of any monitor: scopes are
// RAII, so the open ones of a thread form a stack.
thread_local PerfScope* tInnermost = nullptr;

constexpr const char* kFixedColumns = "frame,frames,frame_ms,not_measured_ms,bytes_sent,bytes_received";

std::string msText(std::int64_t ns, unsigned frames) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", double(ns) / 1e6 / double(frames));
  return text;
}

}  // namespace

PerformanceMonitor::PerformanceMonitor(const Config::Performance& settings, const std::string& role, Clock clock)
    : enabled_(settings.enabled),
      path_(settings.enabled ? OutputPath(settings.output, role) : std::string()),
      interval_(std::max(1u, settings.interval)),
      clock_(std::move(clock)) {
  if (!enabled_) return;
  const std::filesystem::path path(path_);
  if (path.has_parent_path()) {
    std::error_code error;
    std::filesystem::create_directories(path.parent_path(), error);
    if (error)
      throw FileError(path_ + ": cannot create the folder of the performance log (Performance output): " +
                      error.message());
  }
  out_.open(path_, std::ios::out | std::ios::trunc);
  if (!out_)
    throw FileError(path_ + ": cannot write the performance log (Performance output): " + std::strerror(errno));
  std::lock_guard lock(mutex_);
  writeHeader();
}

PerformanceMonitor::~PerformanceMonitor() { Flush(); }

std::chrono::nanoseconds PerformanceMonitor::now() const {
  return clock_ ? clock_() : std::chrono::steady_clock::now().time_since_epoch();
}

std::string PerformanceMonitor::OutputPath(const std::string& pattern, const std::string& role) {
  std::string path;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '%' && i + 1 < pattern.size() && (pattern[i + 1] == '%' || pattern[i + 1] == 's')) {
      path += pattern[++i] == 's' ? role : "%";
    } else {
      path += pattern[i];
    }
  }
  return path;
}

void PerformanceMonitor::checkNoOpenScope(const char* function) const {
  for (const PerfScope* s = tInnermost; s; s = s->outer_)
    AURA_ASSERT(s->monitor_ != this, std::string(function) + ": the scope \"" + std::string(s->phase_) +
                                         "\" is still open on this thread");
}

void PerformanceMonitor::BeginFrame() {
  if (!enabled_) return;
  checkNoOpenScope("aura::PerformanceMonitor::BeginFrame()");
  std::lock_guard lock(mutex_);
  inFrame_ = true;
  frameThread_ = std::this_thread::get_id();
  std::fill(frameNs_.begin(), frameNs_.end(), 0);
  frameMeasuredNs_ = 0;
  frameStart_ = now();
}

void PerformanceMonitor::EndFrame(std::uint64_t frame) {
  if (!enabled_) return;
  const auto end = now();
  checkNoOpenScope("aura::PerformanceMonitor::EndFrame()");
  std::lock_guard lock(mutex_);
  if (!inFrame_) return;
  AURA_ASSERT(frameThread_ == std::this_thread::get_id(),
              "aura::PerformanceMonitor::EndFrame(): called on another thread than BeginFrame()");
  inFrame_ = false;
  const std::int64_t frameNs = (end - frameStart_).count();
  ++rowFrames_;
  rowLastFrame_ = frame;
  rowFrameNs_ += frameNs;
  rowNotMeasuredNs_ += frameNs - frameMeasuredNs_;
  for (std::size_t i = 0; i < frameNs_.size(); ++i) rowNs_[i] += frameNs_[i];
  rowBytesSent_ += bytesSent_.exchange(0, std::memory_order_relaxed);
  rowBytesReceived_ += bytesReceived_.exchange(0, std::memory_order_relaxed);
  if (rowFrames_ == interval_) writeRow();
}

bool PerformanceMonitor::InFrame() const {
  if (!enabled_) return false;
  std::lock_guard lock(mutex_);
  return inFrame_;
}

void PerformanceMonitor::Ring::Add(double v) {
  if (values.size() < kMaxLatencies) {
    values.push_back(v);
  } else {
    values[next] = v;
    next = (next + 1) % kMaxLatencies;
  }
}

void PerformanceMonitor::AddInputLatency(double ms) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  latencies_.Add(ms);
}

void PerformanceMonitor::AddInputFrame(double frameMs) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  inputFrames_.Add(frameMs);
}

PerformanceMonitor::Latency PerformanceMonitor::InputLatency() const {
  std::vector<double> v, frames;
  {
    std::lock_guard lock(mutex_);
    v = latencies_.values;
    frames = inputFrames_.values;
  }
  // Nearest rank: the smallest sample with at least p of them at or below it.
  auto rank = [](std::vector<double>& s, double p) {
    if (s.empty()) return 0.0;
    const std::size_t k = std::size_t(std::ceil(p * double(s.size())));
    std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(k - 1), s.end());
    return s[k - 1];
  };
  Latency l;
  l.count = v.size();
  l.medianMs = rank(v, 0.5);
  l.p95Ms = rank(v, 0.95);
  l.frames = frames.size();
  l.frameMedianMs = rank(frames, 0.5);
  return l;
}

void PerformanceMonitor::Flush() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (rowFrames_ > 0) writeRow();
  if (!failed_) out_.flush();
}

std::size_t PerformanceMonitor::column(std::string_view name) {
  if (const auto it = index_.find(name); it != index_.end()) return it->second;
  const std::size_t i = phases_.size();
  phases_.emplace_back(name);
  index_.emplace(phases_.back(), i);
  frameNs_.push_back(0);
  rowNs_.push_back(0);
  return i;
}

void PerformanceMonitor::record(std::string_view phase, std::int64_t step, std::int64_t selfNs) {
  char stepped[96];
  if (step >= 0) {
    const int n = std::snprintf(stepped, sizeof stepped, "step%lld_%.*s", static_cast<long long>(step),
                                int(std::min<std::size_t>(phase.size(), 64)), phase.data());
    phase = std::string_view(stepped, std::size_t(n));
  }
  std::lock_guard lock(mutex_);
  if (!inFrame_) return;
  frameNs_[column(phase)] += selfNs;
  if (std::this_thread::get_id() == frameThread_) frameMeasuredNs_ += selfNs;
}

void PerformanceMonitor::fail(const std::string& what) {
  if (failed_) return;
  failed_ = true;
  out_.close();
  std::cerr << "aura: performance log " << path_ << ": " << what << "; no more rows are written\n";
}

void PerformanceMonitor::writeHeader() {
  std::string header = kFixedColumns;
  for (const auto& p : phases_) header += "," + p + "_ms";
  const std::size_t added = phases_.size() - headerColumns_;
  if (dataRows_ == 0) {
    out_.close();
    out_.open(path_, std::ios::out | std::ios::trunc);
    out_ << header << "\n";
  } else {
    // A phase first seen after rows were written (say a rank that was an
    // extra rank in binary swap's first frames): the earlier rows get 0 for it.
    out_.close();
    std::ifstream in(path_);
    const std::string temp = path_ + ".tmp";
    std::ofstream rewritten(temp, std::ios::out | std::ios::trunc);
    std::string line;
    std::getline(in, line);  // the old header
    rewritten << header << "\n";
    std::string zeros;
    for (std::size_t i = 0; i < added; ++i) zeros += ",0.000";
    while (std::getline(in, line)) rewritten << line << zeros << "\n";
    rewritten.close();
    if (!in.eof() || !rewritten) return fail("cannot rewrite it with the new column " + phases_.back() + "_ms");
    std::error_code error;
    std::filesystem::rename(temp, path_, error);
    if (error) return fail("cannot replace it with " + temp + ": " + error.message());
    out_.open(path_, std::ios::out | std::ios::app);
  }
  headerColumns_ = phases_.size();
  out_.flush();
  if (!out_) fail("cannot write it");
}

void PerformanceMonitor::writeRow() {
  if (!failed_ && phases_.size() > headerColumns_) writeHeader();
  if (!failed_) {
    std::string row = std::to_string(rowLastFrame_) + "," + std::to_string(rowFrames_) + "," +
                      msText(rowFrameNs_, rowFrames_) + "," + msText(rowNotMeasuredNs_, rowFrames_) + "," +
                      std::to_string(rowBytesSent_) + "," + std::to_string(rowBytesReceived_);
    for (const std::int64_t ns : rowNs_) row += "," + msText(ns, rowFrames_);
    out_ << row << "\n";
    out_.flush();  // a row per interval: readable while the process runs, kept if it is killed
    if (!out_) fail("write failed");
    ++dataRows_;
  }
  rowFrames_ = 0;
  rowFrameNs_ = rowNotMeasuredNs_ = 0;
  std::fill(rowNs_.begin(), rowNs_.end(), 0);
  rowBytesSent_ = rowBytesReceived_ = 0;
}

void PerfScope::start(PerformanceMonitor* monitor, std::string_view phase, std::int64_t step) {
  monitor_ = monitor;
  phase_ = phase;
  step_ = step;
  outer_ = tInnermost;
  tInnermost = this;
  start_ = monitor->now();
}

void PerfScope::stop() {
  const std::int64_t total = (monitor_->now() - start_).count();
  tInnermost = outer_;
  // Only the nearest enclosing scope of the same monitor excludes this time;
  // the scopes above it get it through that one's total.
  for (PerfScope* s = outer_; s; s = s->outer_) {
    if (s->monitor_ == monitor_) {
      s->nestedNs_ += total;
      break;
    }
  }
  monitor_->record(phase_, step_, total - nestedNs_);
}

}  // namespace aura
