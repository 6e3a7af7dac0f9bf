#include "src/core/tasks.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace terrainfo {
namespace {

TEST(TaskGroup, RunsEveryJobAndTheJobsTheyAdd) {
  for (int threads : {1, 2, 5}) {
    TaskGroup group;
    std::vector<std::atomic<int>> runs(20);
    std::atomic<int> first_done{0};
    for (int k = 0; k < 10; ++k) {
      group.Add([&, k](TaskGroup& g) {
        ++runs[k];
        // The last of the first ten to finish releases the ten that depend on all of them.
        if (++first_done == 10) {
          for (int d = 10; d < 20; ++d) {
            g.Then([&, d](TaskGroup&) {
              EXPECT_EQ(first_done.load(), 10);
              ++runs[d];
            });
          }
        }
      });
    }
    group.Run(threads);
    for (int k = 0; k < 20; ++k)
      EXPECT_EQ(runs[k].load(), 1) << "job " << k << ", threads " << threads;
  }
}

TEST(TaskGroup, ThenRunsBeforeQueuedJobs) {
  TaskGroup group;
  std::vector<int> order;  // one thread: no race
  group.Add([&](TaskGroup& g) {
    order.push_back(0);
    g.Then([&](TaskGroup&) { order.push_back(2); });
    g.Then([&](TaskGroup&) { order.push_back(1); });
  });
  group.Add([&](TaskGroup&) { order.push_back(3); });
  group.Run(1);
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
}

TEST(TaskGroup, FirstErrorIsRethrownAndNoNewJobStarts) {
  TaskGroup group;
  std::atomic<int> started{0};
  group.Add([&](TaskGroup&) {
    ++started;
    throw std::runtime_error("disk full");
  });
  for (int k = 0; k < 5; ++k) group.Add([&](TaskGroup&) { ++started; });
  try {
    group.Run(1);
    FAIL() << "expected the job's error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
  EXPECT_EQ(started.load(), 1);
}

TEST(TaskGroup, EmptyGroupReturns) {
  TaskGroup group;
  EXPECT_NO_THROW(group.Run(3));
}

}  // namespace
}  // namespace terrainfo
