// Text for an HTML page (the viewer's and the benchmark's index). No CGAL.
#ifndef QMP_COMMON_HTML_ESCAPE_H
#define QMP_COMMON_HTML_ESCAPE_H

#include <string>

namespace qmp_common {

/// `s` with the characters that HTML gives a meaning (<, >, &, ") written as entities.
inline std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace qmp_common

#endif  // QMP_COMMON_HTML_ESCAPE_H
