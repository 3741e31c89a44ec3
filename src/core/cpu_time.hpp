#pragma once
// Time on this thread's CPU clock (s): the machines are shared, and CPU time is not inflated by waiting for a
// core. The benchmarks and the plan's calibration time work with it.
#include <ctime>

namespace vb {

inline double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace vb
