// Writing the results of qmp_bench: the paper's columns, the markdown and CSV tables, the JSON
// document, and the merge of several JSON documents (shards of one suite). No CGAL.
#ifndef QMP_BENCH_TABLES_H
#define QMP_BENCH_TABLES_H

#include "options.h"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace qmp_bench {

using Json = nlohmann::ordered_json;

/// A column of the paper's evaluation table: from the first of `methods` that was run, either the
/// snapshot after `stages[0]` (field "T" = T-junctions, "S" = patches) or the sum of the times of
/// `stages` ("ms"; "total" = the method's whole time plus the dihedral angles, less fc's "removal"
/// stage, the removal without smoothness measured on a copy for N_t2/N_s2).
struct Paper_column {
  const char* name;
  const char* field;
  std::vector<const char*> methods;
  std::vector<const char*> stages;
};

const std::vector<Paper_column>& paper_columns();

/// The paper's columns of one mesh's JSON object (its "methods" and "dihedral_ms").
Json paper_values(const Json& mesh);

/// The JSON document of a run: the options and the meshes' objects.
Json json_document(const std::vector<Json>& meshes, const Options& o);

/// Merges JSON documents of runs of the same options (e.g. the shards of a suite) into one, with
/// their meshes in the order of the files, or, when every document is a shard (--shard), in the
/// order of the whole suite; the options (command, repeat, methods, fit samples)
/// are the first document's. \throws std::runtime_error if a mesh is in two of them, or a document
/// is not a qmp_bench JSON output.
Json merge_documents(const std::vector<Json>& documents, const std::vector<std::string>& names);

/// Writes `doc` in format `o.format` (md, csv, json); the methods, repeat and fit samples of the
/// tables are the document's.
void write_output(std::ostream& out, const Json& doc, Options o);

/// Writes `dir`/index.html: one row per mesh of `doc` with its numbers per method (patches,
/// T-junctions, G_W, feature coverage, time) and a link to its viewer page (the mesh's "html",
/// written by the run with --html-dir). \throws std::runtime_error if the file cannot be written.
void write_html_index(const std::string& dir, const Json& doc);

}  // namespace qmp_bench

#endif  // QMP_BENCH_TABLES_H
