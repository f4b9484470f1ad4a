// The display server's clock. Its net::Server has no timer, so a thread of
// its own asks for a tick every period, and, given a window's input socket,
// at once when input arrives there: the window's events are then taken (and
// stamped) as they come, not up to a period later.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace aura {

class Ticker {
 public:
  // `post` queues one tick on the server thread; it is called on the
  // ticker's thread. `fd` (-1: none) is watched for input, never read.
  // std::system_error if the thread's wake-up cannot be made.
  Ticker(std::chrono::milliseconds period, int fd, std::function<void()> post);
  ~Ticker();  // stops and joins at once: no post after it
  Ticker(const Ticker&) = delete;
  Ticker& operator=(const Ticker&) = delete;

  // On the server thread, before reading the input: when the fd was first
  // seen readable since the last Rearm (InputClock), 0 if it was not.
  double Seen();
  // On the server thread, once the input is read: watch the fd again. Not
  // before, or the same input, still readable, would wake it again.
  void Rearm();

 private:
  void run();

  using Clock = std::chrono::steady_clock;
  const std::chrono::milliseconds period_;
  int fd_;  // ticker thread; -1 once it failed (ticks by the period only)
  int stopFd_;  // an eventfd: wakes the poll on the fd to stop
  const std::function<void()> post_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool pending_ = false;  // seen readable, not taken yet
  double seen_ = 0;
  std::thread thread_;  // last: starts once the rest is set
};

}  // namespace aura
