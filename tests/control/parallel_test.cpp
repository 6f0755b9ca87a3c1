// The thread pools: ParallelFor's and the WorkerTeam's jobs each run once, whatever the
// scheduling; the first exception comes back to the caller; neither nests.
#include "tetherplan/control/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace tetherplan::control {
namespace {

TEST(WorkerTeam, EveryJobOnceInEveryRunOnTheSameThreads) {
  WorkerTeam team(2);
  ASSERT_EQ(team.threads(), 2u);
  std::set<std::thread::id> seen;
  std::mutex m;
  for (int run = 0; run < 200; ++run) {
    const int n = run % 7 == 0 ? 1 : 50 + run;
    std::vector<int> count(static_cast<std::size_t>(n), 0);
    team.Run(n, [&](int i) {
      ++count[static_cast<std::size_t>(i)];
      EXPECT_TRUE(InParallelWorker());
      std::lock_guard<std::mutex> lock(m);
      seen.insert(std::this_thread::get_id());
    });
    for (int i = 0; i < n; ++i) ASSERT_EQ(count[static_cast<std::size_t>(i)], 1) << "run " << run << " job " << i;
  }
  EXPECT_FALSE(InParallelWorker());
  EXPECT_LE(seen.size(), 2u);  // the caller and the one worker, kept for every run
}

TEST(WorkerTeam, TheFirstExceptionIsRethrownAndTheTeamStillWorks) {
  WorkerTeam team(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(team.Run(100, [&](int i) {
    ++ran;
    if (i == 10) throw std::runtime_error("job 10");
  }), std::runtime_error);
  EXPECT_LE(ran.load(), 100);
  std::atomic<int> after{0};
  team.Run(30, [&](int) { ++after; });
  EXPECT_EQ(after.load(), 30);
}

TEST(WorkerTeam, MadeInsideAWorkerItHasNoThreadsOfItsOwn) {
  ParallelFor(2, [&](int) {
    WorkerTeam inner;
    EXPECT_EQ(inner.threads(), 1u);
    const std::thread::id me = std::this_thread::get_id();
    inner.Run(20, [&](int) { EXPECT_EQ(std::this_thread::get_id(), me); });
  }, 2);
}

TEST(ParallelFor, EveryJobOnceAndTheFirstExceptionRethrown) {
  std::vector<std::atomic<int>> count(500);
  ParallelFor(500, [&](int i) { ++count[static_cast<std::size_t>(i)]; }, 2);
  for (auto& c : count) EXPECT_EQ(c.load(), 1);
  EXPECT_THROW(ParallelFor(50, [](int i) { if (i == 3) throw std::runtime_error("3"); }, 2), std::runtime_error);
}

}  // namespace
}  // namespace tetherplan::control
