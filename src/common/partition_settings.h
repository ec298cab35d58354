// The settings of one partition run as the tool and the benchmark hold them, turned into the
// library's named parameters in one place, and the counts of a partition written into a JSON
// object in one order. Header-only.
#ifndef QMP_COMMON_PARTITION_SETTINGS_H
#define QMP_COMMON_PARTITION_SETTINGS_H

#include <qmp/parameters.h>
#include <qmp/partition_types.h>

#include <cstddef>

namespace qmp_common {

/// Every parameter of `qmp::run_partition_stages()` that the tool and the benchmark set.
struct Partition_settings {
  qmp::Method method = qmp::Method::fc;  // the paper's method, the tool's and the benchmark's default
  double alpha = qmp::defaults::alpha, epsilon = qmp::defaults::epsilon;
  double rho = qmp::defaults::rho;
  bool count_edges = false;  // the feature-curve tests count edges (tau) rather than measure lengths
  std::size_t tau = qmp::defaults::tau;
  double feature_length = qmp::defaults::feature_length;
  double tagging_distance = qmp::defaults::tagging_distance;
  bool tagging = qmp::defaults::tagging;
  bool remove_flat = qmp::defaults::remove_flat_paths;
  double eta = qmp::defaults::eta;
  bool smoothness = qmp::defaults::smoothness;
  double smooth_angle = qmp::defaults::smooth_angle;  // radians
  qmp::Flip_search search = qmp::defaults::flip_search;
  unsigned seed = 0;
};

/// The named parameters of `s`.
inline auto named_parameters(const Partition_settings& s) {
  return qmp::parameters::method(s.method)
      .alpha(s.alpha)
      .epsilon(s.epsilon)
      .rho(s.rho)
      .count_edges(s.count_edges)
      .tau(s.tau)
      .feature_length(s.feature_length)
      .tagging_distance(s.tagging_distance)
      .tagging(s.tagging)
      .remove_flat_paths(s.remove_flat)
      .eta(s.eta)
      .smoothness(s.smoothness)
      .smooth_angle(s.smooth_angle)
      .flip_search(s.search)
      .random_seed(s.seed);
}

/// Writes the counts of `s` into the JSON object `j`: patches, t_junctions, plus_junctions, then
/// (with `path_count`) paths, then cut_paths and traced_edges.
template <typename Json>
void put_statistics(Json& j, const qmp::Partition_statistics& s, bool path_count) {
  j["patches"] = s.patches;
  j["t_junctions"] = s.t_junctions;
  j["plus_junctions"] = s.plus_junctions;
  if (path_count) j["paths"] = s.paths;
  j["cut_paths"] = s.cut_paths;
  j["traced_edges"] = s.traced_edges;
}

}  // namespace qmp_common

#endif  // QMP_COMMON_PARTITION_SETTINGS_H
