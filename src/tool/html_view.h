// The offline HTML viewer of the qmp tool (doc/viewer.md): one self-contained page per run, with
// three.js and its OrbitControls inlined, that shows the mesh, the patches, the paths coloured by
// their cost, the feature curves, extraordinary vertices, seeds and T-junctions, stage by stage;
// and for `qmp fit`, the sampled B-spline surfaces coloured by their deviation from the mesh.
//
// Built as the small library `qmp_html_view` (src/tool/CMakeLists.txt) so that other executables
// (the benchmark) can write the same pages: link it and call write_partition_html() with a report
// in the schema of doc/report.md.
#ifndef QMP_HTML_VIEW_H
#define QMP_HTML_VIEW_H

#include "cli_common.h"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef QMP_WITH_BSPLINE
#include <qmp/bspline/deviation.h>
#endif

namespace qmp_cli {

/// A report that does not fit its mesh (a face or vertex index out of range, a missing key).
struct Invalid_report_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes the page of a partition of `mesh` described by `report` (doc/report.md: `paths`,
/// `face_patch`, optional `feature_curves` and `stages`; a stage with its own `paths` and
/// `face_patch` gets its own view, the last stage without them shows the top-level ones, other
/// stages show their numbers only). Extraordinary vertices, T-junctions and path lengths are
/// computed here. \throws Invalid_report_error if the report does not fit the mesh.
void write_partition_html(std::ostream& out, const Mesh& mesh, const nlohmann::ordered_json& report);

/// The same into `file`, through a Staged_file committed only once the page is complete.
/// \throws Invalid_report_error, std::runtime_error if the file cannot be written.
void write_partition_html(const std::string& file, const Mesh& mesh, const nlohmann::ordered_json& report);

/// The part of a report (doc/report.md) that the viewer reads, made from a partition outcome:
/// `mesh.file`, `method`, `paths`, `stages`, `feature_curves`, `face_patch`.
nlohmann::ordered_json view_report(const std::string& input, const std::string& method, const Partition_outcome& r);

/// The help text of `qmp view`, appended to the tool's usage.
extern const char* const view_usage;

/// Runs `qmp view INPUT REPORT.json -o VIEW.html` with the arguments that follow `view`.
/// \throws Usage_error, qmp::Invalid_mesh_error, Invalid_report_error or std::runtime_error.
int run_view(const std::vector<std::string>& args);

#ifdef QMP_WITH_BSPLINE
/// Writes the page of `qmp fit`: the sampled surfaces of `deviation` (which must hold its samples,
/// `keep_samples(true)`) coloured by deviation, blue 0 .. red max, with a legend in absolute units
/// and relative to the bounding-box diagonal, or in reflection lines (from the samples' normals),
/// switchable with the partitioned mesh of `r`. Large sample lattices are thinned (every k-th
/// sample along u and v, borders kept) to about 120,000 points; the colour scale and the legend use
/// the maximum over all samples, the normals the whole lattice.
void write_fit_html(std::ostream& out, const std::string& input, const std::string& method, const Partition_outcome& r,
                    const qmp::bspline::Deviation_report& deviation);
#endif

}  // namespace qmp_cli

#endif  // QMP_HTML_VIEW_H
