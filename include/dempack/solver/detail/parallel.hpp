#pragma once
// Thread helpers for the solver (private). The force loop partitions its work itself, in
// contiguous blocks per thread, so that consecutive phases over the same particles need no barrier
// and so that every item is written by exactly one thread. Nothing here decides a result: results
// never depend on the number of threads.
#include <atomic>
#include <cstddef>
#include <utility>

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
    for (unsigned spin = 0; generation_.load(std::memory_order_acquire) == generation; ++spin) {
      if (spin < spin_limit) {
        relax();
      } else {
        generation_.wait(generation, std::memory_order_acquire);
      }
    }
  }

 private:
  /// About 80 us of spinning (2^11 pauses of ~40 ns on AMD Zen 2) before sleeping: a step of the
  /// dense 4500-particle bed takes ~200 us on two threads, and waking a sleeping thread costs tens
  /// of microseconds, so the imbalance of a phase is waited out spinning (with 5 us, two threads
  /// gave 1.77x one thread; with 80 us, 1.9x). A peer the scheduler has put aside costs at most this
  /// much before the thread sleeps.
  static constexpr unsigned spin_limit = 1u << 11;

  static void relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  unsigned threads_;
  alignas(64) std::atomic<unsigned> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
};

}  // namespace dempack::detail
