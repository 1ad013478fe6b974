// ThreadSanitizer: the one lock call of Fast DDS that TSan's runtime does not intercept.
//
// libstdc++ 12 (glibc >= 2.34) implements std::timed_mutex::try_lock_until on the steady
// clock with pthread_mutex_clocklock, and Fast DDS 2.9 (Debian libfastrtps2.9) calls it
// for its timed locks (nm -D libfastrtps.so.2.9: an import). Neither GCC 12's
// libtsan nor clang 14's runtime intercepts that function (checked with nm -D: both have
// pthread_mutex_timedlock and pthread_cond_clockwait, not pthread_mutex_clocklock). TSan
// then sees the unlock of a mutex it never saw locked ("unlock of an unlocked mutex",
// StatelessWriter::send_nts, in every DDS process) and loses the order that mutex gives,
// so every access it protects would look like a race. A suppression would hide the report
// but not give back the lost order.
//
// So the TSan build (SWARM_SANITIZE=thread) links this into every executable that links
// Fast DDS (swarm_dds INTERFACE source): the executable's definition comes first in the
// dynamic lookup, calls glibc's, and tells TSan about the lock with its public mutex
// annotations, exactly what its own pthread_mutex_timedlock interceptor does.
#include <dlfcn.h>
#include <pthread.h>
#include <sanitizer/tsan_interface.h>

#include <cerrno>
#include <ctime>

namespace {

using ClockLock = int (*)(pthread_mutex_t*, clockid_t, const timespec*);

ClockLock real_clocklock() {
  static const ClockLock real = reinterpret_cast<ClockLock>(dlsym(RTLD_NEXT, "pthread_mutex_clocklock"));
  return real;
}

}  // namespace

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* m, clockid_t clock, const timespec* abstime) {
  const ClockLock real = real_clocklock();
  if (!real) return ENOSYS;
  // A timed lock is a try lock to TSan: no deadlock report for a lock that may give up.
  __tsan_mutex_pre_lock(m, __tsan_mutex_try_lock);
  const int rc = real(m, clock, abstime);
  __tsan_mutex_post_lock(m, rc == 0 ? __tsan_mutex_try_lock : __tsan_mutex_try_lock_failed, 0);
  return rc;
}
