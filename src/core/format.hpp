#pragma once
// Numbers in messages: `precision` significant digits, stream ("%g"-like) style.
#include <sstream>
#include <string>

namespace vb {

inline std::string format_number(double v, int precision) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

}  // namespace vb
