// BackgroundJob: one job at a time, in order, off the caller's thread; what
// a job throws comes back once, on the caller's thread.
#include "core/base/BackgroundJob.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace aura {
namespace {

TEST(BackgroundJob, jobsRunInOrderOneAtATimeOffTheCallersThread) {
  BackgroundJob worker;
  std::vector<int> done;  // written by the jobs only, read after Wait
  std::atomic<int> running{0};
  std::atomic<bool> overlapped{false}, onCaller{false};
  const auto caller = std::this_thread::get_id();
  for (int i = 0; i < 20; ++i)
    worker.Start([&, i] {
      if (running.fetch_add(1) != 0) overlapped = true;
      if (std::this_thread::get_id() == caller) onCaller = true;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      done.push_back(i);
      running.fetch_sub(1);
    });
  worker.Wait();
  ASSERT_EQ(done.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(done[std::size_t(i)], i);
  EXPECT_FALSE(overlapped);
  EXPECT_FALSE(onCaller);
}

TEST(BackgroundJob, startReturnsWhileTheJobRuns) {
  BackgroundJob worker;
  std::atomic<bool> release{false}, finished{false};
  worker.Start([&] {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    finished = true;
  });
  EXPECT_FALSE(finished);  // the job waits for us, so Start did not wait for it
  release = true;
  worker.Wait();
  EXPECT_TRUE(finished);
}

TEST(BackgroundJob, aJobsExceptionIsRethrownOnceByTheNextStartOrWait) {
  BackgroundJob worker;
  worker.Start([] { throw std::runtime_error("frame 7: rank 2 failed"); });
  bool ran = false;
  try {
    worker.Start([&] { ran = true; });
    FAIL() << "Start did not rethrow";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "frame 7: rank 2 failed");
  }
  EXPECT_FALSE(ran);  // the job after a failure is not started
  EXPECT_NO_THROW(worker.Wait());  // once only
  worker.Start([] { throw std::runtime_error("again"); });
  EXPECT_THROW(worker.Wait(), std::runtime_error);
  EXPECT_NO_THROW(worker.Wait());
}

TEST(BackgroundJob, destructionWaitsForTheRunningJob) {
  std::atomic<bool> finished{false};
  {
    BackgroundJob worker;
    worker.Start([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      finished = true;
    });
    worker.Start([] { throw std::runtime_error("dropped with the worker"); });
  }
  EXPECT_TRUE(finished);
}

}  // namespace
}  // namespace aura
