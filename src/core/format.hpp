#pragma once
// Numbers in messages: `precision` significant digits, stream ("%g"-like) style.
#include <charconv>
#include <sstream>
#include <string>

namespace vb {

inline std::string format_number(double v, int precision) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

// The shortest text that reads back as the same double (1e+300, not 17 digits of rounding noise).
inline std::string format_shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace vb
