// The display's ticker: ticks by its period, and at once when input waits on
// the watched fd (a pipe here, the X connection in the display), once per
// batch until the server thread has read it and rearms it.
#include "displayserver/Ticker.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "aura/Event.h"

namespace aura {
namespace {

using namespace std::chrono_literals;

bool waitFor(const std::atomic<int>& posts, int count) {
  for (int i = 0; i < 1000 && posts.load() < count; ++i) std::this_thread::sleep_for(10ms);
  return posts.load() >= count;
}

TEST(Ticker, ticksByItsPeriodWithoutAnFd) {
  std::atomic<int> posts{0};
  Ticker ticker(5ms, -1, [&] { ++posts; });
  EXPECT_TRUE(waitFor(posts, 3));
  EXPECT_EQ(ticker.Seen(), 0);
}

TEST(Ticker, inputOnTheFdWakesItLongBeforeThePeriod) {
  int pipe[2];
  ASSERT_EQ(::pipe(pipe), 0);
  std::atomic<int> posts{0};
  {
    Ticker ticker(600s, pipe[0], [&] { ++posts; });  // no timed tick within the test
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(posts.load(), 0);
    const double before = InputClock();
    ASSERT_EQ(::write(pipe[1], "x", 1), 1);
    ASSERT_TRUE(waitFor(posts, 1)) << "no tick within 10 s of the input";
    // Still readable, but not taken yet: no second tick for the same input.
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(posts.load(), 1);
    const double seen = ticker.Seen();
    EXPECT_GE(seen, before);
    EXPECT_LE(seen, InputClock());
    // Read, as the server thread's poll does, and only then rearmed: the
    // input it read, readable until then, wakes nothing more and is not
    // stamped again (it was, when the stamp was taken before the read).
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(posts.load(), 1);
    EXPECT_EQ(ticker.Seen(), seen);
    char byte;
    ASSERT_EQ(::read(pipe[0], &byte, 1), 1);
    ticker.Rearm();
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(posts.load(), 1);
    EXPECT_EQ(ticker.Seen(), 0);
    ASSERT_EQ(::write(pipe[1], "y", 1), 1);
    EXPECT_TRUE(waitFor(posts, 2)) << "the next input woke nothing";
    EXPECT_GT(ticker.Seen(), seen);
  }  // the destructor ends the 600 s poll at once
  ::close(pipe[0]);
  ::close(pipe[1]);
}

}  // namespace
}  // namespace aura
