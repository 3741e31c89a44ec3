#pragma once
// RunLock: one process at a time writes into a run folder. The lock is an flock(2) on DIR/run.lock, which the
// kernel releases when its holder exits in any way (kill −9 included), so a lock left by a dead run is
// recognised as stale and taken over; a live holder is named (pid, host, start time) in the refusal.
#include <optional>
#include <string>

namespace vb::io {

class RunLock {
 public:
  // Creates DIR (and the lock file) when missing. Throws vb::Error naming the holder when another process
  // holds the folder. On a stale lock (its holder died), prints a note to stderr and removes the temporaries
  // (NAME.tmp.PID) that dead writers left in DIR and DIR/checkpoint.
  explicit RunLock(const std::string& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  RunLock(RunLock&& o) noexcept;
  RunLock& operator=(RunLock&&) = delete;

  const std::string& path() const { return path_; }

  // For a command that reads a run folder without writing into it: throws vb::Error naming the holder while a
  // run holds DIR's lock; creates nothing.
  static void check_free(const std::string& dir);
  // The holder's line ("pid … on …, started …") while a run holds DIR's lock; nothing when none does.
  static std::optional<std::string> holder(const std::string& dir);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace vb::io
