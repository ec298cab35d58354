// The tables of qmp_bench --sweep: per setting of fc, the medians over the meshes (Markdown) and
// one CSV row per mesh and setting; per mesh and tolerance, the layouts by tolerance
// (--sweep tolerance).
#ifndef QMP_BENCH_SWEEP_TABLES_H
#define QMP_BENCH_SWEEP_TABLES_H

#include "tables.h"

#include <ostream>
#include <vector>

namespace qmp_bench {

/// Whether some mesh has sweep rows.
bool has_sweep(const std::vector<Json>& meshes);
/// The Markdown tables of the sweep.
void md_sweep(std::ostream& out, const std::vector<Json>& meshes);
/// The CSV of the sweep: one row per mesh and setting.
void write_sweep_csv(std::ostream& out, const std::vector<Json>& meshes);

/// Whether some mesh has the rows of --sweep tolerance.
bool has_tolerance_sweep(const std::vector<Json>& meshes);
/// The Markdown tables of --sweep tolerance: patches per mesh and tolerance, then every row.
void md_tolerance_sweep(std::ostream& out, const std::vector<Json>& meshes);
/// The CSV of --sweep tolerance: per mesh, one row for the default layout ("default") and one per
/// tolerance ("tolerance"), what plot_tolerance_sweep.gp draws.
void write_tolerance_sweep_csv(std::ostream& out, const std::vector<Json>& meshes);

}  // namespace qmp_bench

#endif  // QMP_BENCH_SWEEP_TABLES_H
