// Numbers given to command-line options, for the tool and the benchmark: the whole text must be
// the number, and a bad value is reported with the option's name. Header-only; `Error` is the
// exception type the caller reports usage errors with.
#ifndef QMP_COMMON_PARSE_NUMBER_H
#define QMP_COMMON_PARSE_NUMBER_H

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

namespace qmp_common {

/// The finite number `text` given to `option`. \throws Error otherwise.
template <typename Error = std::invalid_argument>
double parse_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value))
    throw Error("option " + option + " needs a number, not '" + text + "'");
  return value;
}

/// The integer `text` given to `option`, in [lo, hi]. \throws Error otherwise.
template <typename Error = std::invalid_argument>
long parse_integer(const std::string& option, const std::string& text, long lo, long hi) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < lo || value > hi)
    throw Error("option " + option + " needs an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
                ", not '" + text + "'");
  return value;
}

}  // namespace qmp_common

#endif  // QMP_COMMON_PARSE_NUMBER_H
