// oneTBB's parallel_for for the B-spline module; under ThreadSanitizer, two std::threads instead.
//
// Debian's libtbb is not built with ThreadSanitizer: its scheduler hands tasks between threads
// inside the library, where TSan does not see the synchronisation, and TSan then reports races in
// TBB's own inline code (the partitioner, the task objects) on every loop. What the TSan build must
// check is qmp's loop bodies: there each range is split in two halves run at the same time on two
// std::threads (a nested loop splits again), whose start and join TSan sees, so that a body that
// shares data between chunks is reported and nothing else is. The results do not depend on how the
// range is split (the callers combine per-chunk results in index order), so both builds give the
// same results.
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
#include <thread>
#endif

namespace qmp {
namespace bspline {
namespace internal {

/// `tbb::parallel_for(range, body)` for a `tbb::blocked_range`; under ThreadSanitizer its two
/// halves on two threads (see the top of this file).
template <typename Range, typename Body>
void parallel_for(const Range& range, const Body& body) {
#ifdef QMP_TSAN
  if (range.size() < 2) {
    if (!range.empty()) body(range);
    return;
  }
  const auto middle = range.begin() + (range.end() - range.begin()) / 2;
  std::thread first([&] { body(Range(range.begin(), middle)); });
  body(Range(middle, range.end()));
  first.join();
#else
  tbb::parallel_for(range, body);
#endif
}

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_PARALLEL_H
