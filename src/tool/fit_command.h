// `qmp fit`: partition a quad mesh, fit a B-spline surface to every patch, measure the deviation
// and export the surfaces (doc/bspline.md). Built when the B-spline module (qmp::bspline) is.
#ifndef QMP_FIT_COMMAND_H
#define QMP_FIT_COMMAND_H

#include <string>
#include <vector>

namespace qmp_cli {

/// The help text of `qmp fit` (`qmp fit --help` adds the partition options and the exit statuses).
extern const char* const fit_usage;

/// Runs `qmp fit` with the arguments that follow `fit`; returns the exit status.
/// \throws Usage_error, qmp::Invalid_mesh_error, qmp::Partition_failure or std::runtime_error, which
/// main() maps to exit codes. Nothing is written unless everything succeeded.
int run_fit(const std::vector<std::string>& args);

}  // namespace qmp_cli

#endif  // QMP_FIT_COMMAND_H
