// The embedded DEM's threads: a fixed pool that runs one loop at a time over contiguous chunks,
// several a thread, which the caller and the workers take in turn. Written by hand rather than
// left to OpenMP because the wait between loops decides the speed on a shared machine and OpenMP
// gives a program no say in it: libgomp reads its wait policy (OMP_WAIT_POLICY, GOMP_SPINCOUNT)
// from the environment once, as it loads, and by default spins for about 300,000 rounds, so that
// with another process busy two threads ran slower than one. Here a waiter spins briefly (a
// partner that is running arrives within it), then sleeps until woken: on an idle machine it
// costs what spinning costs; on a busy one the core goes to whoever has work (docs/dem.md,
// "Threads and a shared machine").
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace regolith::dem {

// How long a waiter spins, and then yields, before it sleeps.
struct WaitPolicy {
  // Busy-wait rounds, a pause instruction each: 4,000 take 71 us on the 2-core AMD EPYC VM of
  // docs/performance.md.
  int spin_rounds = 4000;
  // sched_yield rounds after the spin: none by default. Beside a busy process a yield returns
  // only after that process's time slice (50 took 60-70 ms there), so a yielding waiter would
  // see its next loop a slice late; a sleeper is woken at once.
  int yield_rounds = 0;
};

class WorkerPool {
 public:
  // threads >= 1: the caller and threads - 1 workers, started on the first parallel loop.
  explicit WorkerPool(int threads, WaitPolicy policy = {});
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }
  // Chunks a parallel loop is cut into: several a thread. Each thread runs its own share first,
  // the same beads loop after loop (they stay in its core's cache), then takes chunks left in
  // the others' shares, so that a thread the scheduler has set aside (another process is running
  // on its core) holds up the loop by one chunk at most, not by its whole share.
  int chunks() const { return chunks_; }

  // body(begin, end, chunk) over [0, n) cut into chunks() contiguous chunks of nearly equal size,
  // thread t's share the t-th run of them, each chunk run once by the caller (thread 0) or a worker
  // (chunk < chunks()); all of it on the caller as chunk 0
  // when !parallel, threads() == 1 or n < chunks(). Returns when every chunk is done. Which thread
  // runs a chunk varies from run to run: a body whose result depends on it is not deterministic.
  // Not reentrant: one loop at a time, from one calling thread.
  void run(std::size_t n, bool parallel, const std::function<void(std::size_t, std::size_t, int)>& body);

  // [begin, end) of chunk c of n items in `chunks` chunks (the first n % chunks take one more).
  static std::pair<std::size_t, std::size_t> chunk(std::size_t n, int chunks, int c);

 private:
  void start();
  void work(int self);
  void take_chunks(int self);   // runs chunks of the current loop, its own share first, until none is left
  bool take_from(int owner);    // one chunk of `owner`'s share; false when none is left
  // Waits until pred() holds: spin, yield, then sleep on cv_ (woken by notify()).
  template <class Pred>
  void wait_for(Pred pred);
  void notify();

  static constexpr int kChunksPerThread = 8;
  int threads_, chunks_;
  WaitPolicy policy_;
  std::vector<std::thread> workers_;
  // The current loop, written by the caller before it publishes the loop's tickets.
  const std::function<void(std::size_t, std::size_t, int)>* body_ = nullptr;
  std::size_t n_ = 0;
  // Per thread's share, (loop number << 32) | its next chunk: one fetch_add hands out a chunk. A
  // number of kChunksPerThread or more says the share has none left. One cache line each.
  struct alignas(64) Ticket {
    std::atomic<std::uint64_t> next{0};
  };
  std::vector<Ticket> tickets_;
  std::atomic<std::uint64_t> loop_{0};   // bumped once a loop: the workers' start signal
  std::atomic<int> done_{0};             // chunks of the current loop finished
  std::atomic<int> sleepers_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
};

}  // namespace regolith::dem
