// CallExecutor (server/api/call_executor.h): inline runs, FIFO order of queued tasks, and the
// destructor finishing queued tasks. Plain threads; no gRPC. (Admission is SlotPool's, tested
// in conversion_test.cc.)
#include "server/api/call_executor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "absl/synchronization/notification.h"
#include "absl/time/clock.h"
#include "tests/server/wait_for.h"

namespace transmomo::server {
namespace {

using transmomo::testing::WaitFor;
constexpr absl::Duration kWait = absl::Seconds(10);

TEST(CallExecutorTest, AnIdleExecutorRunsTheTaskOnTheCallingThread) {
  CallExecutor executor(/*capacity=*/2);
  std::thread::id ran_on;
  EXPECT_TRUE(executor.TryRunInline([&] { ran_on = std::this_thread::get_id(); }));
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  EXPECT_EQ(executor.running(), 0);
}

TEST(CallExecutorTest, OnlyMaxInlineTasksRunInlineAtOnce) {
  CallExecutor executor(/*capacity=*/2, /*max_inline=*/1);
  absl::Notification inside, release;
  std::thread first([&] {
    EXPECT_TRUE(executor.TryRunInline([&] {
      inside.Notify();
      release.WaitForNotification();
    }));
  });
  inside.WaitForNotification();
  // Capacity is free but one task already runs inline: the second goes to a worker.
  EXPECT_FALSE(executor.TryRunInline([] { ADD_FAILURE() << "ran inline"; }));
  absl::Notification ran;
  std::thread::id worker;
  executor.Submit([&] {
    worker = std::this_thread::get_id();
    ran.Notify();
  });
  EXPECT_TRUE(ran.WaitForNotificationWithTimeout(absl::Seconds(10)));
  EXPECT_NE(worker, std::this_thread::get_id());
  release.Notify();
  first.join();
}

TEST(CallExecutorTest, QueuedTasksRunInOrderAndAreNotOvertakenInline) {
  CallExecutor executor(/*capacity=*/1);
  absl::Notification started, release;
  executor.Submit([&] {
    started.Notify();
    release.WaitForNotification();
  });
  started.WaitForNotification();
  EXPECT_EQ(executor.running(), 1);
  absl::Mutex mu;
  std::vector<int> order;
  for (int i = 0; i < 3; ++i) {
    executor.Submit([&, i] {
      absl::MutexLock lock(&mu);
      order.push_back(i);
    });
  }
  EXPECT_EQ(executor.queued(), 3);
  // Capacity is taken and tasks wait: an inline run would overtake them, so it is refused.
  EXPECT_FALSE(executor.TryRunInline([] { ADD_FAILURE() << "ran inline"; }));
  release.Notify();
  EXPECT_TRUE(WaitFor(
      [&] {
        absl::MutexLock lock(&mu);
        return order.size() == 3;
      },
      kWait));
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(WaitFor([&] { return executor.running() == 0 && executor.queued() == 0; }, kWait));
  EXPECT_TRUE(executor.TryRunInline([] {}));
}

TEST(CallExecutorTest, TheDestructorRunsEveryQueuedTask) {
  std::atomic<int> ran{0};
  {
    CallExecutor executor(/*capacity=*/1);
    absl::Notification release;
    executor.Submit([&] { release.WaitForNotification(); });
    for (int i = 0; i < 50; ++i) executor.Submit([&] { ran.fetch_add(1); });
    release.Notify();
  }
  EXPECT_EQ(ran.load(), 50);
}

}  // namespace
}  // namespace transmomo::server
