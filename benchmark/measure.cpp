#include "measure.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include <sys/mman.h>
#include <time.h>

namespace qmp_bench {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) / 1e6;
}

double status_mb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(field);
  while (std::getline(in, line))
    if (line.compare(0, n, field) == 0 && line.size() > n && line[n] == ':')
      return std::stod(line.substr(n + 1)) / 1024.0;
  return -1;
}

bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void flush_caches() {
  const std::size_t size = 64u << 20;
  void* p = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return;
  volatile char* buffer = static_cast<volatile char*>(p);
  for (std::size_t i = 0; i < size; i += 64) buffer[i] = static_cast<char>(i);
  long sum = 0;
  for (std::size_t i = 0; i < size; i += 64) sum += buffer[i];
  munmap(p, size);
  if (sum == 1) std::fprintf(stderr, " ");
}

void Peak_rss::start() {
  peak_ = 0;
  reset_peak_rss();
}
void Peak_rss::pause() { peak_ = std::max(peak_, status_mb("VmHWM")); }
void Peak_rss::resume() { reset_peak_rss(); }
double Peak_rss::peak() const { return std::max(peak_, status_mb("VmHWM")); }

}  // namespace qmp_bench
