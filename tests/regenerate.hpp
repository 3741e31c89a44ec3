#pragma once
// The one switch for the tests' stored references (golden images, reference cases, the viewer's recorded
// input): VB_REGENERATE=1 (scripts/regenerate) writes what the code makes now instead of comparing with it.
// Look at every changed file before committing it: a test can only catch what differs from what was approved.
#include <cstdlib>
#include <string>

namespace vb::test {

inline bool regenerate() {
  const char* v = std::getenv("VB_REGENERATE");
  return v && std::string(v) == "1";
}

}  // namespace vb::test
