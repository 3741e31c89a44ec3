#include "io/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace vb::io {
namespace {

std::string read_all(int fd) {
  std::string s;
  char buf[512];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0 && s.size() < 4096;)
    s.append(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

std::string holder_line() {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  char when[64] = "?";
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  if (::gmtime_r(&t, &tm)) std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return "pid " + std::to_string(::getpid()) + " on " + host + ", started " + when + "\n";
}

}  // namespace

RunLock::RunLock(const std::string& dir) : path_(dir + "/run.lock") {
  make_dirs(dir);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("cannot open the run folder's lock " + path_ + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = read_all(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw Error(dir + " is in use by another run (" + (holder.empty() ? "holder unknown" : holder) +
                  "): wait for it to finish, stop it, or choose another --out");
    throw Error("cannot lock " + path_ + ": " + std::strerror(err));
  }
  // A released lock is left empty; text in it means its holder died without releasing it (kill −9, a crash).
  const std::string stale = read_all(fd_);
  if (!stale.empty()) {
    std::fprintf(stderr,
                 "vibrobed: note: %s was left by a run that is no longer running (%s); taking it over\n",
                 path_.c_str(), stale.c_str());
  }
  // Temporaries of writers that no longer exist, in every subfolder: a killed run's, or a command's that
  // wrote here without the lock.
  remove_stale_temporaries_of_run(dir);
  const std::string line = holder_line();
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size()))
    std::fprintf(stderr, "vibrobed: note: could not record this run in %s\n", path_.c_str());
}

RunLock::RunLock(RunLock&& o) noexcept : path_(std::move(o.path_)), fd_(o.fd_) {
  o.fd_ = -1;
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  // Emptied before unlocking: the next run sees a clean release, not a stale lock.
  [[maybe_unused]] const int rc = ::ftruncate(fd_, 0);
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

}  // namespace vb::io
