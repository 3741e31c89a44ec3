#pragma once
// What the observers' files share (observers*.cpp only).
#include <cstddef>
#include <string>

#include "core/error.hpp"
#include "dem/sample.hpp"
#include "stats/config.hpp"

namespace vb::stats::detail {

// Pixels in one phase slice's map.
inline std::size_t plane(const Config& c) {
  return static_cast<std::size_t>(c.nz) * c.nx;
}

inline void need_intruders(const dem::Sample& s, std::size_t n, const char* who) {
  if (s.large.size() < n)
    throw Error(std::string("the ") + who + " observer needs " + std::to_string(n) +
                " intruder(s) but the sample has " + std::to_string(s.large.size()));
}

}  // namespace vb::stats::detail
