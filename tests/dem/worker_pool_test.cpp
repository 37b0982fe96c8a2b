// The embedded DEM's thread pool (src/dem/worker_pool.h): every item of every loop once, each
// chunk once, with each wait path (spin, yield, sleep) taken.
#include "dem/worker_pool.h"
#include "regolith/dem/simulation.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <sched.h>
#include <thread>
#include <vector>

namespace regolith::dem {
namespace {

TEST(WorkerPool, ChunksAreContiguousNearlyEqualAndCoverTheRange) {
  for (std::size_t n : {0u, 1u, 2u, 7u, 1000u, 1001u})
    for (int k : {1, 2, 3, 8}) {
      std::size_t next = 0, smallest = n, largest = 0;
      for (int c = 0; c < k; ++c) {
        const auto [b, e] = WorkerPool::chunk(n, k, c);
        EXPECT_EQ(b, next);
        next = e;
        smallest = std::min(smallest, e - b), largest = std::max(largest, e - b);
      }
      EXPECT_EQ(next, n);
      EXPECT_LE(largest - smallest, 1u);   // as schedule(static): the first n % k take one more
    }
}

// Many loops in a row, each item counted: a lost wake-up hangs, a chunk run twice or skipped
// miscounts.
void every_item_once(const WaitPolicy& policy, int threads, int loops) {
  WorkerPool pool(threads, policy);
  std::vector<std::atomic<int>> hits(5000);
  std::vector<std::atomic<int>> chunks_seen(static_cast<std::size_t>(pool.chunks()));
  for (int l = 0; l < loops; ++l) {
    const std::size_t n = 1000 + static_cast<std::size_t>(l % 7) * 500;
    pool.run(n, true, [&](std::size_t b, std::size_t e, int chunk) {
      for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1, std::memory_order_relaxed);
      chunks_seen[static_cast<std::size_t>(chunk)].fetch_add(1, std::memory_order_relaxed);
    });
  }
  std::vector<int> want(5000, 0);
  for (int l = 0; l < loops; ++l)
    for (std::size_t i = 0; i < 1000 + static_cast<std::size_t>(l % 7) * 500; ++i) ++want[i];
  for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i].load(), want[i]) << "item " << i;
  for (const auto& c : chunks_seen) EXPECT_EQ(c.load(), loops);   // each chunk once a loop
}

TEST(WorkerPool, EveryItemOnceWhetherTheWaiterSpinsYieldsOrSleeps) {
  every_item_once(WaitPolicy{}, 2, 2000);
  every_item_once(WaitPolicy{0, 20}, 2, 2000);   // yield, then sleep
  every_item_once(WaitPolicy{0, 0}, 2, 2000);    // sleep at once: every wake-up through the mutex
  every_item_once(WaitPolicy{0, 0}, 4, 500);     // more threads than this machine's cores
}

TEST(WorkerPool, AThreadHeldUpDoesNotHoldUpTheLoopBeyondItsChunk) {
  // The worker's chunk stalls for 30 ms (a thread the scheduler set aside): the caller, once it
  // sees the worker hold a chunk, takes every other chunk, so the loop waits for that one only.
  WorkerPool pool(2);
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> by_caller{0}, by_worker{0};
  pool.run(100000, true, [&](std::size_t, std::size_t, int) {
    if (std::this_thread::get_id() != caller) {
      by_worker.fetch_add(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      return;
    }
    // Wait (at most 5 s) for the worker to hold its chunk.
    for (int i = 0; i < 5000 && by_worker.load() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    by_caller.fetch_add(1);
  });
  EXPECT_EQ(by_worker.load(), 1);
  EXPECT_EQ(by_caller.load(), pool.chunks() - 1);
}

TEST(WorkerPool, SmallOrSerialLoopsStayOnTheCaller) {
  WorkerPool pool(2);
  const std::thread::id caller = std::this_thread::get_id();
  bool elsewhere = false;
  auto body = [&](std::size_t, std::size_t, int) { elsewhere |= std::this_thread::get_id() != caller; };
  pool.run(100000, false, body);
  pool.run(static_cast<std::size_t>(pool.chunks()) - 1, true, body);   // fewer items than chunks
  EXPECT_FALSE(elsewhere);
  int calls = 0;
  pool.run(0, true, [&](std::size_t, std::size_t, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(WorkerPool, AWorkerThatSleptIsWokenForTheNextLoop) {
  // Past the spin and the yields the worker sleeps; the next loop must still reach it.
  WorkerPool pool(2, WaitPolicy{10, 1});
  std::atomic<int> items{0};
  auto count = [&](std::size_t b, std::size_t e, int) { items.fetch_add(static_cast<int>(e - b)); };
  pool.run(100, true, count);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  pool.run(100, true, count);
  EXPECT_EQ(items.load(), 200);
}

TEST(DefaultThreads, LeavesOutACoreThatAnotherTaskIsBusyOn) {
  cpu_set_t set;
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const int cores = CPU_COUNT(&set);
  EXPECT_GE(default_threads(), 1);
  EXPECT_LE(default_threads(), cores);
  // A spinning thread is a running task beside this one: one core fewer (at least one thread).
  std::atomic<bool> stop{false};
  std::thread spinner([&] {
    while (!stop.load()) {
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const int with_spinner = default_threads();
  stop.store(true);
  spinner.join();
  EXPECT_LE(with_spinner, std::max(1, cores - 1));
}

}  // namespace
}  // namespace regolith::dem
