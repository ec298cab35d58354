// The formatting of the values in the tables (table_format.h).
#include "table_format.h"

#include <iomanip>
#include <sstream>

namespace qmp_bench {

const std::string dash = "\xE2\x80\x93";  // "–": no value

std::string fmt(const Json& v, int digits, bool fixed) {
  if (v.is_null()) return dash;
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    std::ostringstream out;
    if (fixed)
      out << std::fixed << std::setprecision(digits) << v.get<double>();
    else
      out << std::setprecision(digits) << v.get<double>();
    return out.str();
  }
  return v.get<std::string>();
}

const Json& at(const Json& j, std::initializer_list<const char*> keys) {
  static const Json null = nullptr;
  const Json* p = &j;
  for (const char* k : keys) {
    if (!p->is_object() || !p->contains(k)) return null;
    p = &(*p)[k];
  }
  return *p;
}

std::string ms(const Json& v) {  // times: 3 significant digits, at least 2 decimals below 1 ms
  if (v.is_null()) return dash;
  const double x = v.get<double>();
  std::ostringstream out;
  if (x < 1)
    out << std::fixed << std::setprecision(3) << x;
  else if (x < 100)
    out << std::fixed << std::setprecision(1) << x;
  else
    out << std::fixed << std::setprecision(0) << x;
  return out.str();
}

std::string escape_md(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  for (char& ch : s)
    if (ch == '\n') ch = ' ';
  return s;
}

std::string csv_field(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>(), q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch == '\n' ? ' ' : ch);
    return q + "\"";
  }
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_float()) {
    std::ostringstream out;
    out << std::setprecision(6) << v.get<double>();
    return out.str();
  }
  return v.dump();
}

}  // namespace qmp_bench
