// One job at a time on a thread of its own, for work that may run beside
// the caller's next step (send_buffer's overlap: frame N composites while
// frame N+1 renders).
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace aura {

// Jobs run one after the other, in the order given. A job bounds its own
// waits (network timeouts, say): Wait has none of its own. What a job throws
// is kept and rethrown once, by the next Start or Wait on the caller's
// thread, so a failure surfaces there and not on the worker.
class BackgroundJob {
 public:
  BackgroundJob();
  // Waits for the job that runs; what it threw is dropped.
  ~BackgroundJob();
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;

  // Wait(), then hands `job` to the thread and returns.
  void Start(std::function<void()> job);
  // Until no job runs; rethrows what the last one threw, if it did.
  void Wait();

 private:
  void run();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> job_;  // handed over, not yet taken by the thread
  bool busy_ = false;          // a job waits or runs
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread thread_;  // last: it starts once the rest is ready
};

}  // namespace aura
