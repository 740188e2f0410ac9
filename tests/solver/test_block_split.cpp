// detail::BlockSplit, the threads' blocks of particles: where rebalance() moves the bounds for
// given work times. The rule: each thread's cost per item uniform over its block; the bounds go
// halfway to where the costs would be equal, no block below a quarter of an equal share.
#include <doctest/doctest.h>

#include <cstddef>
#include <vector>

#include <dempack/solver/detail/parallel.hpp>

using dempack::detail::BlockSplit;

TEST_CASE("BlockSplit starts with equal blocks") {
  BlockSplit s;
  CHECK_FALSE(s.matches(3, 10));
  s.reset(3, 10);
  CHECK(s.matches(3, 10));
  CHECK_FALSE(s.matches(2, 10));
  CHECK_FALSE(s.matches(3, 11));
  CHECK(s.bounds() == std::vector<std::size_t>{0, 3, 6, 10});
  CHECK(s.block(1) == std::pair<std::size_t, std::size_t>{3, 6});
}

TEST_CASE("BlockSplit moves a bound halfway to equal work time") {
  BlockSplit s;
  s.reset(2, 1000);
  // Thread 0 took 3 s for 500 items, thread 1 1 s: equal time puts the bound where thread 0's
  // cost reaches 2 s, at 2/3 of its block (333.3); halfway from 500: 416.7.
  s.add_busy(0, 3.0);
  s.add_busy(1, 1.0);
  s.rebalance();
  CHECK(s.bounds() == std::vector<std::size_t>{0, 417, 1000});
  // Times are cleared: with none recorded, nothing moves.
  s.rebalance();
  CHECK(s.bounds() == std::vector<std::size_t>{0, 417, 1000});
  // Equal times are balanced work: nothing moves.
  s.add_busy(0, 1.5);
  s.add_busy(1, 1.5);
  s.rebalance();
  CHECK(s.bounds() == std::vector<std::size_t>{0, 417, 1000});
}

TEST_CASE("BlockSplit with three threads walks the cost across blocks") {
  BlockSplit s;
  s.reset(3, 900);   // 0 300 600 900
  // Times 100, 300 and 200 s (costs per item 1/3, 1 and 2/3 s; 200 s per thread when even).
  s.add_busy(0, 100);
  s.add_busy(1, 300);
  s.add_busy(2, 200);
  s.rebalance();
  // Target 1: thread 0's 100 s plus 100 of thread 1's 300 s -> 300 + 100 = 400; halfway: 350.
  // Target 2: 400 s -> all of 0 and 1 -> 600; halfway: 600.
  CHECK(s.bounds() == std::vector<std::size_t>{0, 350, 600, 900});
}

TEST_CASE("BlockSplit never starves a thread, and ignores unusable times") {
  BlockSplit s;
  s.reset(2, 1000);
  for (int k = 0; k < 20; ++k) {   // thread 0 a thousand times slower per item, again and again
    s.add_busy(0, 1000.0);
    s.add_busy(1, 1.0);
    s.rebalance();
  }
  CHECK(s.bounds() == std::vector<std::size_t>{0, 125, 1000});   // a quarter of 500
  s.add_busy(0, 1.0);   // thread 1 recorded nothing (a zero time): no move
  s.rebalance();
  CHECK(s.bounds() == std::vector<std::size_t>{0, 125, 1000});
  s.reset(1, 1000);   // one thread: nothing to balance
  s.add_busy(0, 2.0);
  s.rebalance();
  CHECK(s.bounds() == std::vector<std::size_t>{0, 1000});
}
