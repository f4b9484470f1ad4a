#include "displayserver/Ticker.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <system_error>

#include "aura/Event.h"

namespace aura {

Ticker::Ticker(std::chrono::milliseconds period, int fd, std::function<void()> post)
    : period_(period), fd_(fd), stopFd_(::eventfd(0, EFD_CLOEXEC)), post_(std::move(post)) {
  if (stopFd_ < 0) throw std::system_error(errno, std::generic_category(), "the display's ticker: eventfd");
  thread_ = std::thread([this] { run(); });
}

Ticker::~Ticker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  const std::uint64_t one = 1;
  (void)!::write(stopFd_, &one, sizeof one);  // a poll() on the fd ends now
  thread_.join();
  ::close(stopFd_);
}

double Ticker::Seen() {
  std::lock_guard lock(mutex_);
  return seen_;
}

void Ticker::Rearm() {
  {
    std::lock_guard lock(mutex_);
    seen_ = 0;
    pending_ = false;
  }
  wake_.notify_all();
}

void Ticker::run() {
  std::unique_lock lock(mutex_);
  auto due = Clock::now() + period_;
  while (!stop_) {
    if (fd_ >= 0 && !pending_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - Clock::now());
      lock.unlock();
      pollfd p[2] = {{fd_, POLLIN, 0}, {stopFd_, POLLIN, 0}};
      const int ready = ::poll(p, 2, int(std::max<std::chrono::milliseconds::rep>(0, left.count())));
      lock.lock();
      if (stop_) break;
      if (ready > 0 && (p[0].revents & (POLLERR | POLLHUP | POLLNVAL))) {
        fd_ = -1;  // the connection is gone: GLFW will say so; ticks go on
      } else if (ready > 0 && (p[0].revents & POLLIN)) {
        seen_ = InputClock();
        pending_ = true;
        post_();
        continue;
      }
    } else {
      // Until the period is up, or the posted tick took the input.
      wake_.wait_until(lock, due, [this] { return stop_ || (fd_ >= 0 && !pending_); });
    }
    if (stop_) break;
    if (Clock::now() >= due) {
      post_();
      due = Clock::now() + period_;
    }
  }
}

}  // namespace aura
