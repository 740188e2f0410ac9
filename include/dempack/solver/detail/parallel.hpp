#pragma once
// Thread helpers for the solver (private). The force loop partitions its work itself, in
// contiguous blocks per thread, so that consecutive phases over the same particles need no barrier
// and so that every item is written by exactly one thread. Nothing here decides a result: results
// never depend on the number of threads.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#define DEMPACK_OMP(directive) _Pragma(#directive)
#else
#define DEMPACK_OMP(directive)
#endif

namespace dempack::detail {

inline int thread_index() noexcept {
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}

inline int thread_count() noexcept {
#if defined(_OPENMP)
  return omp_get_num_threads();
#else
  return 1;
#endif
}

/// Threads a parallel region started now would get.
inline int max_threads() noexcept {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// The calling thread's contiguous block [first, second) of n items.
inline std::pair<std::size_t, std::size_t> thread_block(std::size_t n) noexcept {
  const auto t = static_cast<std::size_t>(thread_index());
  const auto nt = static_cast<std::size_t>(thread_count());
  return {n * t / nt, n * (t + 1) / nt};
}

/// The threads' contiguous blocks of n items, [bounds[t], bounds[t + 1]), moved between steps so
/// that every thread works about as long. Equal blocks assume equal cores, and a shared or virtual
/// machine does not give them: on the project's 2-vCPU VM one vCPU ran the dense bed 5-25% slower
/// than the other, pinned, with nothing else running, so with equal halves the fast thread waited
/// at every barrier (two threads 1.4x one; 1.7x with the halves balanced). A block decides only
/// which thread does an item, never a result (every sum is taken in an order fixed by ids), so the
/// split may follow the clock.
class BlockSplit {
 public:
  bool matches(std::size_t threads, std::size_t n) const noexcept {
    return busy_.size() == threads && !bounds_.empty() && bounds_.back() == n;
  }

  /// Equal blocks of n items for `threads` threads.
  void reset(std::size_t threads, std::size_t n) {
    bounds_.resize(threads + 1);
    for (std::size_t t = 0; t <= threads; ++t) bounds_[t] = n * t / threads;
    next_.resize(threads + 1);
    busy_.assign(threads, Busy{});
  }

  std::pair<std::size_t, std::size_t> block(std::size_t t) const noexcept { return {bounds_[t], bounds_[t + 1]}; }
  const std::vector<std::size_t>& bounds() const noexcept { return bounds_; }

  /// Thread t worked this many seconds (its waits at barriers excluded). Each thread writes its own
  /// cache line.
  void add_busy(std::size_t t, double seconds) noexcept { busy_[t].seconds += seconds; }

  /// Moves every bound halfway to where the busy times since the last call say the work would be
  /// even (each thread's cost per item taken as uniform over its block), and clears the times.
  /// Halfway, because one interval's times are noisy (a thread put aside by the scheduler); no
  /// block shrinks below a quarter of an equal share, so one bad interval cannot starve a thread.
  /// Called by one thread while the others wait.
  void rebalance() noexcept {
    if (bounds_.empty()) return;
    const std::size_t threads = busy_.size(), n = bounds_.back();
    const std::size_t least = std::max<std::size_t>(1, n / (4 * std::max<std::size_t>(threads, 1)));
    double total = 0;
    bool usable = threads > 1 && n >= threads * least;
    for (std::size_t t = 0; t < threads; ++t) {
      usable = usable && busy_[t].seconds > 0 && std::isfinite(busy_[t].seconds) && bounds_[t + 1] > bounds_[t];
      total += busy_[t].seconds;
    }
    if (usable) {
      std::vector<std::size_t>& next = next_;   // sized by reset(): nothing allocated here
      next = bounds_;
      std::size_t t = 0;
      double before = 0;   // busy seconds of the blocks before t
      for (std::size_t k = 1; k < threads; ++k) {
        const double want = total * static_cast<double>(k) / static_cast<double>(threads);
        while (t + 1 < threads && before + busy_[t].seconds < want) {
          before += busy_[t].seconds;
          ++t;
        }
        const double fraction = std::clamp((want - before) / busy_[t].seconds, 0.0, 1.0);
        const double even = static_cast<double>(bounds_[t]) + fraction * static_cast<double>(bounds_[t + 1] - bounds_[t]);
        const double moved = 0.5 * (static_cast<double>(bounds_[k]) + even);
        next[k] = std::clamp(static_cast<std::size_t>(std::llround(moved)), next[k - 1] + least,
                             n - (threads - k) * least);
      }
      bounds_.swap(next);
    }
    for (auto& b : busy_) b.seconds = 0;
  }

 private:
  struct alignas(64) Busy {
    double seconds = 0;
  };
  std::vector<std::size_t> bounds_;
  std::vector<std::size_t> next_;
  std::vector<Busy> busy_;
};

/// Spin-wait hint to the CPU.
inline void relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

/// About 80 us of spinning (2^11 pauses of ~40 ns on AMD Zen 2) before a waiting thread sleeps: a
/// step of the dense 4500-particle bed takes ~200 us on two threads, and waking a sleeping thread
/// costs tens of microseconds, so the imbalance of a phase is waited out spinning (with 5 us, two
/// threads gave 1.77x one thread; with 80 us, 1.9x). A peer the scheduler has put aside costs at
/// most this much before the thread sleeps.
inline constexpr unsigned spin_limit = 1u << 11;

/// Waits until done(word) holds: spins up to spin_limit times, then sleeps on the word (C++20
/// atomic wait), waking at each change of it. The load acquires, so every write released into the
/// word before the value that satisfied done is visible on return.
template <class Word, class Done>
void spin_then_wait(const std::atomic<Word>& word, Done done) noexcept {
  for (unsigned spin = 0;; ++spin) {
    const Word seen = word.load(std::memory_order_acquire);
    if (done(seen)) return;
    if (spin < spin_limit) {
      relax();
    } else {
      word.wait(seen, std::memory_order_acquire);
    }
  }
}

/// A thread's progress through the steps of a run, for the threads that need a part of its work:
/// it publishes step s once that part of step s is done, and a reader waits for it (spinning
/// briefly, then sleeping: spin_then_wait). Everything written before publish(s) is visible to a
/// thread after its wait_for(s) returns.
class StepFlag {
 public:
  /// Steps are counted modulo 2^32 (a 32-bit word is what the OS waits on directly); a reader
  /// waiting for step s only ever sees s - 1 or s, because the publisher cannot get two steps
  /// ahead of it (the barrier at the start of each step).
  void publish(std::uint64_t step) noexcept {
    step_.store(static_cast<std::uint32_t>(step), std::memory_order_release);
    step_.notify_all();
  }
  void wait_for(std::uint64_t step) const noexcept {
    const auto want = static_cast<std::uint32_t>(step);
    spin_then_wait(step_, [want](std::uint32_t seen) { return seen == want; });
  }

 private:
  alignas(64) std::atomic<std::uint32_t> step_{0};
};

/// A barrier for the threads of one parallel region that spins briefly, then sleeps (C++20
/// atomic wait). OpenMP's own barrier spins for a long time before it sleeps, which is fastest on
/// an idle machine but very slow when the cores are shared with other work (a test suite running
/// tests side by side, a busy node): a thread then spins for milliseconds waiting for a peer that
/// the scheduler has put aside. Every write made before arrive_and_wait() is visible to every
/// thread after it.
class Barrier {
 public:
  explicit Barrier(unsigned threads) noexcept : threads_(threads) {}
  Barrier(const Barrier&) = delete;
  Barrier& operator=(const Barrier&) = delete;

  void arrive_and_wait() noexcept {
    if (threads_ <= 1) return;
    const unsigned generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_acq_rel);
      generation_.notify_all();
      return;
    }
    spin_then_wait(generation_, [generation](unsigned seen) { return seen != generation; });
  }

 private:
  unsigned threads_;
  alignas(64) std::atomic<unsigned> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
};

}  // namespace dempack::detail
