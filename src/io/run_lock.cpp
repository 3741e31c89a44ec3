#include "io/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace vb::io {
namespace {

// The holder's line: at most its first 200 bytes up to the first line break, control characters shown as '?'
// (the file is ours, but a message never prints whatever someone put there).
std::string read_all(int fd) {
  char buf[200];
  const ssize_t n = ::pread(fd, buf, sizeof buf, 0);
  std::string s;
  for (ssize_t i = 0; i < n && buf[i] != '\n' && buf[i] != '\r'; ++i)
    s += static_cast<unsigned char>(buf[i]) < 0x20 || buf[i] == 0x7f ? '?' : buf[i];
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

std::string in_use(const std::string& dir, const std::string& holder) {
  return dir + " is in use by another run (" + (holder.empty() ? "holder unknown" : holder) +
         "): wait for it to finish, stop it, or choose another --out";
}

}  // namespace

std::optional<std::string> RunLock::holder(const std::string& dir) {
  const std::string path = dir + "/run.lock";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return std::nullopt;  // no lock (or none we would follow): no run holds the folder
  std::optional<std::string> h;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_SH | LOCK_NB) != 0 &&
      errno == EWOULDBLOCK) {
    h = read_all(fd);
    if (h->empty()) *h = "holder unknown";
  }
  ::close(fd);  // also releases the shared lock, when it was taken
  return h;
}

void RunLock::check_free(const std::string& dir) {
  if (const auto h = holder(dir)) throw Error(in_use(dir, *h));
}

RunLock::RunLock(const std::string& dir) : path_(dir + "/run.lock") {
  make_dirs(dir);
  // Never through a link (the lock is emptied on release: a link would empty its target) and never waiting
  // (a FIFO blocks open(2) without O_NONBLOCK); only a regular file is a lock.
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (fd_ < 0 && errno == ELOOP)
    throw Error(path_ +
                " is a symbolic link, not a run lock: vibrobed does not follow it; remove the link (" +
                path_ + ") or choose another --out");
  if (fd_ < 0) throw Error("cannot open the run folder's lock " + path_ + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw Error(path_ + " is not a regular file (a FIFO, device or folder), not a run lock: remove it (" +
                path_ + ") or choose another --out");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = read_all(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) throw Error(in_use(dir, holder));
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
