#include "soty/core/parallel.hpp"

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace soty {
namespace {

TEST(ParallelFor, EveryIndexOnceWhateverTheThreads) {
  for (int threads : {1, 2, 5, 64}) {
    std::vector<std::atomic<int>> hits(37);
    ParallelFor(37, threads, [&](int i) { ++hits[static_cast<std::size_t>(i)]; });
    for (int i = 0; i < 37; ++i) EXPECT_EQ(hits[static_cast<std::size_t>(i)], 1) << i;
  }
  ParallelFor(0, 3, [](int) { FAIL() << "no task for n = 0"; });
}

TEST(ParallelFor, OneThreadRunsInOrderOnTheCaller) {
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  ParallelFor(5, 1, [&](int i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ParallelFor, UsesSeveralThreads) {
  std::mutex m;
  std::set<std::thread::id> ids;
  std::atomic<int> waiting{0};
  ParallelFor(2, 2, [&](int) {
    // Both tasks wait for each other, so they must run on two threads at once.
    ++waiting;
    while (waiting.load() < 2) std::this_thread::yield();
    std::lock_guard lock(m);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(ids.size(), 2u);
}

TEST(ParallelFor, RethrowsTheLowestFailingIndexAndStopsStarting) {
  std::atomic<int> started{0};
  try {
    ParallelFor(100, 1, [&](int i) {
      ++started;
      if (i == 3 || i == 5) throw std::runtime_error("task " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 3");
  }
  EXPECT_EQ(started, 4);  // 0..3, nothing after the failure
  for (int threads : {2, 4}) {
    try {
      ParallelFor(50, threads, [&](int i) {
        if (i % 7 == 6) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 6") << threads;
    }
  }
}

}  // namespace
}  // namespace soty
