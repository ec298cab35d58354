// The tables of qmp_bench --sweep: per setting of fc, the medians over the meshes (Markdown) and
// one CSV row per mesh and setting.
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

}  // namespace qmp_bench

#endif  // QMP_BENCH_SWEEP_TABLES_H
