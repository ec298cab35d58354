// How the tables of qmp_bench write their values (Markdown and CSV), shared by tables.cpp and
// sweep_tables.cpp.
#ifndef QMP_BENCH_TABLE_FORMAT_H
#define QMP_BENCH_TABLE_FORMAT_H

#include "tables.h"

#include <initializer_list>
#include <string>

namespace qmp_bench {

/// "–": no value.
extern const std::string dash;

/// `v` as a table cell: `digits` significant digits (or decimals with `fixed`), yes/no, or dash.
std::string fmt(const Json& v, int digits = 3, bool fixed = false);
/// `j[k0][k1]...`, or null if a key is missing.
const Json& at(const Json& j, std::initializer_list<const char*> keys);
/// A time in ms: 3 significant digits, at least 2 decimals below 1 ms.
std::string ms(const Json& v);
/// `s` in a Markdown table cell.
std::string escape_md(std::string s);
/// `v` as a CSV field.
std::string csv_field(const Json& v);

}  // namespace qmp_bench

#endif  // QMP_BENCH_TABLE_FORMAT_H
