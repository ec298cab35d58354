// Numbers and angles given to command-line options, for the tool and the benchmark: the whole text
// must be the value, and a bad value is reported with the option's name. Header-only; `Error` is
// the exception type the caller reports usage errors with.
#ifndef QMP_COMMON_PARSE_NUMBER_H
#define QMP_COMMON_PARSE_NUMBER_H

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

namespace qmp_common {

/// Whether the whole of `text` is a finite number, then put into `value`.
inline bool read_finite_number(const std::string& text, double& value) {
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == text.size() && std::isfinite(value);
}

/// The finite number `text` given to `option`. \throws Error otherwise.
template <typename Error = std::invalid_argument>
double parse_number(const std::string& option, const std::string& text) {
  double value = 0;
  if (!read_finite_number(text, value)) throw Error("option " + option + " needs a number, not '" + text + "'");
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

/// The angle `text` given to `option`, in radians, which must lie in [lo, hi] (within [0, pi]): a
/// number with the unit `deg` or `rad` (`25deg`, `0.436rad`), or a bare number, in radians as
/// everywhere in qmp. A bare number above `hi` that would be in range in degrees is surely in
/// degrees: the error says so.
/// \throws Error otherwise.
template <typename Error = std::invalid_argument>
double parse_angle(const std::string& option, const std::string& text, double lo, double hi) {
  const double pi = 3.14159265358979323846;
  auto ends_with = [&](const char* unit) {
    const std::size_t n = std::char_traits<char>::length(unit);
    return text.size() > n && text.compare(text.size() - n, n, unit) == 0;
  };
  const bool degrees = ends_with("deg"), radians = ends_with("rad");
  const std::string number = degrees || radians ? text.substr(0, text.size() - 3) : text;
  double value = 0;
  if (!read_finite_number(number, value))
    throw Error("option " + option + " needs an angle (radians, or with the unit deg or rad: 25deg, 0.436rad), not '" +
                text + "'");
  const double angle = degrees ? value * pi / 180 : value;
  if (!degrees && !radians && value > hi && value * pi / 180 >= lo && value * pi / 180 <= hi)
    throw Error("option " + option + " takes radians: '" + text + "' is surely in degrees; write " + text + "deg");
  if (!(angle >= lo && angle <= hi)) {
    auto both = [&](double x) {
      std::string r = std::to_string(x), d = std::to_string(x * 180 / pi);
      for (std::string* s : {&r, &d}) {  // the digits that say something
        s->erase(s->find_last_not_of('0') + 1);
        if (s->back() == '.') s->pop_back();
      }
      return (x == pi ? std::string("pi") : r) + " (" + d + "deg)";
    };
    throw Error("option " + option + " needs an angle from " + both(lo) + " to " + both(hi) + ", not '" + text + "'");
  }
  return angle;
}

/// A tolerance: a length relative to the mesh's bounding-box diagonal or in the mesh's units.
struct Tolerance_value {
  double value = 0;
  bool absolute = false;  ///< in the mesh's units; else a fraction of the diagonal
};

/// The tolerance `text` given to `option`: a bare number is a fraction of the bounding-box
/// diagonal in (0, 1) (`0.002`), a number with `%` a percentage of it (`0.2%`, in (0, 100)), a
/// number with the unit `units` a length in the mesh's units (`0.05units`, > 0). A bare number of
/// 1 or more would be the whole part or more: surely a percentage or a length, refused with the
/// two spellings to choose from. \throws Error otherwise.
template <typename Error = std::invalid_argument>
Tolerance_value parse_tolerance(const std::string& option, const std::string& text) {
  auto ends_with = [&](const std::string& unit) {
    return text.size() > unit.size() && text.compare(text.size() - unit.size(), unit.size(), unit) == 0;
  };
  const bool percent = ends_with("%"), units = ends_with("units");
  const std::string number = text.substr(0, text.size() - (percent ? 1 : units ? 5 : 0));
  double value = 0;
  if (!read_finite_number(number, value))
    throw Error("option " + option +
                " needs a tolerance: a fraction of the bounding-box diagonal (0.002), a percentage of it (0.2%) or a "
                "length in the mesh's units (0.05units), not '" +
                text + "'");
  if (!(value > 0)) throw Error("option " + option + " needs a tolerance above 0, not '" + text + "'");
  if (units) return {value, true};
  if (percent) {
    if (!(value < 100))
      throw Error("option " + option + " needs a percentage of the bounding-box diagonal below 100, not '" + text +
                  "'");
    return {value / 100, false};
  }
  if (!(value < 1))
    throw Error("option " + option + ": '" + text +
                "' as a fraction of the bounding-box diagonal would be the whole part or more; write " + text +
                "% for a percentage of the diagonal or " + text + "units for a length in the mesh's units");
  return {value, false};
}

}  // namespace qmp_common

#endif  // QMP_COMMON_PARSE_NUMBER_H
