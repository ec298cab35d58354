// Measuring for qmp_bench: the clock, the resident set (current and peak) and cache eviction.
// Linux only (/proc/self/status, /proc/self/clear_refs); no CGAL.
#ifndef QMP_BENCH_MEASURE_H
#define QMP_BENCH_MEASURE_H

#include <vector>

namespace qmp_bench {

/// Milliseconds of a steady clock.
double now_ms();

/// Milliseconds of CPU time of the process (user + system, all its threads): what a time
/// measured on a loaded machine is compared by.
double cpu_ms();

/// A field of /proc/self/status in MB (VmRSS, VmHWM), or -1.
double status_mb(const char* field);

/// Resets VmHWM to the current RSS (Linux >= 4.0).
bool reset_peak_rss();

/// The median of `v` (0 for none).
double median(std::vector<double> v);

/// Evicts the caches: writes and reads a buffer well beyond the last-level cache, mapped for the
/// occasion and unmapped after; the peak RSS it causes is taken out by `Peak_rss`.
void flush_caches();

/// The peak RSS of a phase, leaving out excursions of the benchmark's own (the cache flush):
/// `pause()` before one records the peak so far, `resume()` after it resets VmHWM.
class Peak_rss {
 public:
  void start();
  void pause();
  void resume();
  double peak() const;

 private:
  double peak_ = 0;
};

}  // namespace qmp_bench

#endif  // QMP_BENCH_MEASURE_H
