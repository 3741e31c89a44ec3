#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "core/files.hpp"

namespace vb::io {

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  // A new file, never an existing name (a link planted there would be written through): what is in the way is
  // this pid's leftover or not ours, and is removed (unlink removes a link, not its target).
  const int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  int fd = ::open(tmp.c_str(), flags, 0644);
  if (fd < 0 && errno == EEXIST && ::unlink(tmp.c_str()) == 0) fd = ::open(tmp.c_str(), flags, 0644);
  if (fd < 0) throw Error("cannot write " + tmp + ": " + std::strerror(errno));
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (w < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw Error("cannot write " + tmp + ": " + why + " (disk full?); the previous " + path +
                  " is untouched");
    }
    off += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw Error("cannot flush " + tmp + " to disk; the previous " + path + " is untouched");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw Error("cannot rename " + tmp + " to " + path + ": " + why);
  }
  const auto dir = std::filesystem::path(path).parent_path();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::vector<unsigned char> read_file(const std::string& path, std::uint64_t max_bytes,
                                     const std::string& what) {
  const std::string bytes = read_regular_file(path, max_bytes, what);
  return std::vector<unsigned char>(bytes.begin(), bytes.end());
}

void remove_stale_temporaries(const std::string& folder) {
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator(folder, ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 >= name.size()) continue;
    const std::string pid_text = name.substr(at + 5);
    if (pid_text.size() > 9 || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    // Only a writer that no longer exists: a live process (even an unrelated one that reused the pid) keeps
    // it.
    if (pid == ::getpid() || pid <= 0 || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    const auto type = it->symlink_status(ec).type();
    if (type == std::filesystem::file_type::regular) std::filesystem::remove(it->path(), ec);
    // A staging folder (io::write_fields writes DIR/fields.tmp.PID and swaps it in whole). A set put aside
    // (NAME.old.tmp.PID, where the swap had to be two renames) whose replacement never arrived goes back.
    if (type != std::filesystem::file_type::directory) continue;
    const std::string base = name.substr(0, at);
    if (base.size() > 4 && base.compare(base.size() - 4, 4, ".old") == 0 &&
        !std::filesystem::exists(it->path().parent_path() / base.substr(0, base.size() - 4), ec) &&
        ::rename(it->path().c_str(), (it->path().parent_path() / base.substr(0, base.size() - 4)).c_str()) ==
            0)
      continue;
    std::filesystem::remove_all(it->path(), ec);
  }
}

void remove_stale_temporaries_of_run(const std::string& dir, int depth) {
  remove_stale_temporaries(dir);
  if (depth <= 0) return;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator(dir, ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    std::error_code e2;
    // Real subfolders only (no links out of the run folder), and not another run's folder (replicas/rK, a
    // reference): that one is cleaned when its own lock is taken.
    if (it->symlink_status(e2).type() != std::filesystem::file_type::directory) continue;
    if (std::filesystem::exists(it->path() / "run.lock", e2)) continue;
    remove_stale_temporaries_of_run(it->path().string(), depth - 1);
  }
}

bool file_exists(const std::string& path) {
  return std::filesystem::exists(path);
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

void make_dirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw Error("cannot create folder " + path + ": " + ec.message());
}

}  // namespace vb::io
