#include "worker_pool.h"

#include <sched.h>

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace regolith::dem {

namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace

WorkerPool::WorkerPool(int threads, WaitPolicy policy)
    : threads_(std::max(1, threads)),
      chunks_(threads_ * kChunksPerThread),
      policy_(policy),
      tickets_(static_cast<std::size_t>(threads_)) {}

WorkerPool::~WorkerPool() {
  if (workers_.empty()) return;
  stop_.store(true);
  loop_.fetch_add(1);
  notify();
  for (std::thread& t : workers_) t.join();
}

std::pair<std::size_t, std::size_t> WorkerPool::chunk(std::size_t n, int chunks, int c) {
  const std::size_t k = static_cast<std::size_t>(chunks), i = static_cast<std::size_t>(c);
  const std::size_t base = n / k, extra = n % k;   // the first `extra` chunks take one more
  const std::size_t begin = i * base + std::min(i, extra);
  return {begin, begin + base + (i < extra ? 1 : 0)};
}

template <class Pred>
void WorkerPool::wait_for(Pred pred) {
  for (int i = 0; i < policy_.spin_rounds; ++i) {
    if (pred()) return;
    cpu_relax();
  }
  for (int i = 0; i < policy_.yield_rounds; ++i) {
    if (pred()) return;
    sched_yield();
  }
  // Sleep. The count goes up before the last look, and a notifier reads it after changing what
  // pred() reads (both sequentially consistent): either this look sees the change or the
  // notifier sees a sleeper and wakes it under the mutex.
  std::unique_lock<std::mutex> lock(mutex_);
  sleepers_.fetch_add(1);
  cv_.wait(lock, pred);
  sleepers_.fetch_sub(1);
}

void WorkerPool::notify() {
  if (sleepers_.load() == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  cv_.notify_all();
}

void WorkerPool::start() {
  workers_.reserve(static_cast<std::size_t>(threads_ - 1));
  for (int id = 1; id < threads_; ++id) workers_.emplace_back([this, id] { work(id); });
}

void WorkerPool::work(int self) {
  std::uint64_t seen = 0;
  for (;;) {
    wait_for([&] { return loop_.load() != seen; });
    seen = loop_.load();
    if (stop_.load()) return;
    take_chunks(self);
  }
}

// A chunk number below kChunksPerThread belongs to the loop that published the ticket: that loop
// cannot end before the chunk is done, so body_ and n_ stay its own meanwhile (the ticket's
// fetch_add reads the caller's publishing store, and with it what was written before).
bool WorkerPool::take_from(int owner) {
  const std::uint64_t t = tickets_[static_cast<std::size_t>(owner)].next.fetch_add(1);
  const int k = static_cast<int>(t & 0xffffffffu);
  if (k >= kChunksPerThread) return false;
  const int c = owner * kChunksPerThread + k;
  const auto [b, e] = chunk(n_, chunks_, c);
  if (b < e) (*body_)(b, e, c);
  if (done_.fetch_add(1) + 1 == chunks_) notify();   // the last chunk wakes the caller
  return true;
}

void WorkerPool::take_chunks(int self) {
  while (take_from(self)) {
  }
  for (int i = 1; i < threads_; ++i)
    while (take_from((self + i) % threads_)) {
    }
}

void WorkerPool::run(std::size_t n, bool parallel, const std::function<void(std::size_t, std::size_t, int)>& body) {
  if (!parallel || threads_ == 1 || n < static_cast<std::size_t>(chunks_)) {
    if (n > 0) body(0, n, 0);
    return;
  }
  if (workers_.empty()) start();
  body_ = &body;
  n_ = n;
  done_.store(0);
  const std::uint64_t loop = loop_.load() + 1;
  for (Ticket& t : tickets_) t.next.store(loop << 32);   // publishes body_ and n_ with the chunks
  loop_.store(loop);
  notify();
  take_chunks(0);
  wait_for([&] { return done_.load() == chunks_; });
}

}  // namespace regolith::dem
