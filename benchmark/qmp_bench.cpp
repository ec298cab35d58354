// qmp_bench: the benchmark executable over mesh suites (benchmark/README.md).
//
//   qmp_bench SUITE... [--methods mcg,sc,pf,fc] [--repeat N] [--format md|csv|json] [-o FILE]
//             [--refine 0,1,2] [--jobs N] [--shard I/N] [--html-dir DIR] [--no-fit] [--fit-samples K]
//             [--no-fork]
//   qmp_bench --from-json A.json [B.json ...] [--format md|csv|json] [-o FILE]
//
// Every mesh runs in a child process (fork): its peak RSS (VmHWM) is its own, and a crash of one
// mesh is reported in the table instead of ending the run. The child sends its results to the parent
// as one JSON object per mesh (the objects of the `--format json` output); the parent writes the
// tables from them.
//
//   options.cpp   the options and the list of cases (suites, refinement levels, shards)
//   suite.cpp     the child processes, up to --jobs at once
//   run_case.cpp  one mesh: every method through qmp::run_partition_stages() (the only CGAL unit)
//   measure.cpp   clock, RSS, peak RSS, cache flush
//   tables.cpp    the paper's columns, markdown, CSV, JSON, and the merge of JSON outputs
#include "options.h"
#include "suite.h"
#include "tables.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

using namespace qmp_bench;

void emit(const std::string& text, const Options& o) {
  if (o.output.empty()) {
    std::cout << text;
    return;
  }
  std::ofstream out(o.output);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + o.output);
}

int render_json_files(const Options& o) {
  std::vector<Json> documents;
  for (const std::string& file : o.from_json) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file + ": cannot open the file for reading");
    try {
      documents.push_back(Json::parse(in));
    } catch (const Json::parse_error& e) {
      throw std::runtime_error(file + ": not JSON: " + e.what());
    }
  }
  const Json doc = merge_documents(documents, o.from_json);
  std::ostringstream text;
  write_output(text, doc, o);
  emit(text.str(), o);
  if (!o.html_dir.empty()) write_html_index(o.html_dir, doc);
  return 0;
}

int run(const Options& o) {
  const std::vector<Case> cases = collect_cases(o);
  if (cases.empty()) {
    std::fprintf(stderr, "qmp_bench: no mesh in %s%s\n", o.suites.front().c_str(),
                 o.shards > 1 ? " (in this shard)" : "");
    return 1;
  }
  const Json doc = json_document(run_suite(cases, o), o);
  std::ostringstream text;
  write_output(text, doc, o);
  emit(text.str(), o);
  if (!o.html_dir.empty()) write_html_index(o.html_dir, doc);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse_options(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qmp_bench: %s\n", e.what());
    print_usage(stderr);
    return 2;
  }
  try {
    return o.from_json.empty() ? run(o) : render_json_files(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qmp_bench: %s\n", e.what());
    return 1;
  }
}
