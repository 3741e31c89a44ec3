#pragma once
// The program's number formatting, in one place: messages (significant digits), axes and colour bars (fixed
// decimals, a true minus sign), files (the shortest text that reads back the same).
#include <charconv>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace vb {

inline std::string format_number(double v, int precision) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

// Axis and colour-bar labels: `decimals` after the point, "−1.5" with a true minus sign, never "−0".
inline std::string format_decimals(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals < 0 ? 0 : decimals, v);
  std::string s = buf;
  const bool zero = s.find_first_not_of("-0.") == std::string::npos;
  if (s[0] == '-') s = zero ? s.substr(1) : "\u2212" + s.substr(1);
  return s;
}

// A number for people in the largest unit it reaches: `units` from the largest, each with its size; below
// the last, the last ("%.0f"), else one decimal.
struct HumanUnit {
  double size;
  const char* name;
};
template <std::size_t N>
std::string human_scaled(double v, const HumanUnit (&units)[N]) {
  char t[32];
  for (std::size_t i = 0; i + 1 < N; ++i)
    if (v >= units[i].size) {
      std::snprintf(t, sizeof t, "%.1f %s", v / units[i].size, units[i].name);
      return t;
    }
  std::snprintf(t, sizeof t, "%.0f %s", v / units[N - 1].size, units[N - 1].name);
  return t;
}

// A duration for people (estimates, reports): "42 s", "1.5 min", "2.3 h", "1.2 d".
inline std::string human_seconds(double s) {
  static constexpr HumanUnit kUnits[] = {{86400, "d"}, {3600, "h"}, {60, "min"}, {1, "s"}};
  return human_scaled(s, kUnits);
}

// A size for people: "812 kB", "3.4 MB", "13.8 TB".
inline std::string human_bytes(double b) {
  static constexpr HumanUnit kUnits[] = {{1e12, "TB"}, {1e9, "GB"}, {1e6, "MB"}, {1e3, "kB"}};
  return human_scaled(b, kUnits);
}

// The shortest text that reads back as the same double (1e+300, not 17 digits of rounding noise).
inline std::string format_shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A list for a message: "a, b, c", at most `max` items then "…", "none" when empty.
inline std::string format_list(const std::vector<std::string>& v, std::size_t max = 12) {
  std::string t;
  for (std::size_t i = 0; i < v.size() && i < max; ++i) t += (t.empty() ? "" : ", ") + v[i];
  if (v.size() > max) t += ", …";
  return t.empty() ? std::string("none") : t;
}

}  // namespace vb
