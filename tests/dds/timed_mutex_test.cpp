// std::timed_mutex::try_lock_until on the steady clock, the lock Fast DDS's TimedMutex
// takes (pthread_mutex_clocklock). Under TSan (build-tsan/) this fails with "unlock of an
// unlocked mutex" and a data race on `count` unless tests/sanitizers/tsan_clocklock.cpp
// makes the lock visible to TSan; in every build it checks the mutual exclusion.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>

TEST(TimedMutex, SteadyClockLockOrdersTheAccessesItGuards) {
  std::timed_mutex m;
  int count = 0;  // plain int: only the mutex orders the two threads' increments
  auto work = [&] {
    for (int i = 0; i < 1000; ++i) {
      while (!m.try_lock_until(std::chrono::steady_clock::now() + std::chrono::milliseconds(50))) {
      }
      ++count;
      m.unlock();
    }
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
  EXPECT_EQ(count, 2000);
}
