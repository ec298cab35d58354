// The times of one case of qmp_bench (case_times.h).
#include "case_times.h"

#include "measure.h"

#include <cstdio>
#include <utility>

#include <unistd.h>

namespace qmp_bench {

Json method_medians(const Json& result, const std::vector<Method_run>& runs) {
  Json res = result;
  if (res.contains("error")) return res;
  std::vector<double> total, check, reset;
  std::map<std::string, std::vector<double>> per_stage;
  for (const Method_run& run : runs) {
    total.push_back(run.ms);
    check.push_back(run.check_ms);
    reset.push_back(run.reset_ms);
    for (const auto& [name, ms] : run.stage_ms) per_stage[name].push_back(ms);
  }
  res["ms"] = median(total);
  Json stages = Json::object();
  for (const char* key : {"dihedral", "seeds", "features", "trace", "cut", "flip", "removal", "removal_smooth"})
    if (per_stage.count(key)) stages[key] = median(per_stage[key]);
  stages["check"] = median(check);
  stages["reset"] = median(reset);
  res["stages_ms"] = stages;
  return res;
}

void walk_ratios(const Walk_times& walk, const Json& methods, Json& j) {
  if (walk.warm_ms.empty()) return;
  j["traced_edges"] = walk.traced_edges;
  j["walk_ms"] = median(walk.warm_ms);
  j["walk_cold_ms"] = median(walk.cold_ms);
  if (!methods.contains("mcg") || !methods["mcg"].contains("stages_ms") || walk.traced_edges == 0) return;
  const double trace = methods["mcg"]["stages_ms"]["trace"].get<double>();
  if (j["walk_ms"].get<double>() > 0) j["trace_walk_ratio"] = trace / j["walk_ms"].get<double>();
  if (j.contains("trace_walk_ratio") && j["walk_cold_ms"].get<double>() > 0)
    j["trace_cold_walk_ratio"] = trace / j["walk_cold_ms"].get<double>();
}

Progress::Progress(bool on, std::size_t k, std::size_t n, std::string name)
    : on_(on && isatty(STDERR_FILENO)), k_(k), n_(n), name_(std::move(name)) {}

void Progress::operator()(const std::string& what) const {
  if (!on_) return;
  std::fprintf(stderr, "\r\033[Kmesh %zu of %zu: %s: %s", k_, n_, name_.c_str(), what.c_str());
  std::fflush(stderr);
}

}  // namespace qmp_bench
