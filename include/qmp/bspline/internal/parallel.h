// oneTBB's parallel_for for the B-spline module, with the join made visible to ThreadSanitizer.
//
// Debian's libtbb is not built with ThreadSanitizer: a parallel_for returns once its tasks are
// done, but the wait that orders them before the return runs inside the library, where TSan does
// not see it, so every result written by a task and read after the loop would be reported as a
// race. Under TSan each task releases a token when its chunk is done and the caller acquires it
// after the loop: the order TBB guarantees, stated to TSan. Elsewhere this is tbb::parallel_for.
#ifndef QMP_BSPLINE_INTERNAL_PARALLEL_H
#define QMP_BSPLINE_INTERNAL_PARALLEL_H

#include <tbb/parallel_for.h>

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define QMP_TSAN 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define QMP_TSAN 1
#endif
#ifdef QMP_TSAN
#include <sanitizer/tsan_interface.h>
#endif

namespace qmp {
namespace bspline {
namespace internal {

/// `tbb::parallel_for(range, body)`, the chunks ordered before the return for ThreadSanitizer too.
template <typename Range, typename Body>
void parallel_for(const Range& range, const Body& body) {
#ifdef QMP_TSAN
  char token = 0;
  tbb::parallel_for(range, [&](const Range& chunk) {
    body(chunk);
    __tsan_release(&token);
  });
  __tsan_acquire(&token);
#else
  tbb::parallel_for(range, body);
#endif
}

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_PARALLEL_H
