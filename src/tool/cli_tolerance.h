// The layout by tolerance of `--tolerance` for the subcommands that fit (cli_tolerance.cpp, fit_command.cpp):
// the one place of the tool, with fit_command.cpp, that compiles the B-spline fitting.
#ifndef QMP_CLI_TOLERANCE_H
#define QMP_CLI_TOLERANCE_H

#include "cli_common.h"

#include <qmp/bspline/tolerance_layout.h>

namespace qmp_cli {

struct Tolerance_outcome {
  qmp::bspline::Tolerance_layout layout;
};

}  // namespace qmp_cli

#endif  // QMP_CLI_TOLERANCE_H
