#pragma once
// The two clocks work is timed with. This thread's CPU time (s): the machines are shared, and CPU time is not
// inflated by waiting for a core; the benchmarks and the plan's calibration time work with it. The wall clock
// (s since a steady_clock point): what a user waits, for reports and for work done by other processes or
// threads (encoders, ffmpeg).
#include <chrono>
#include <ctime>

namespace vb {

inline double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline double wall_seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace vb
