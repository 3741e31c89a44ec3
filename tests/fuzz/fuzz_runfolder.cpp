// Fuzz target: a run folder's files as another (dead, buggy or hostile) process may have left them, through
// the readers the program applies to them: the run lock's stale-lock handling (io::RunLock, which removes
// the dead writers' temporaries with io::remove_stale_temporaries), the fields index and its arrays
// (io::read_fields) and the NPY decoder on its own (io::decode_npy). Each either works or throws one
// vb::Error; any other exception, a crash, undefined behaviour or a hang is a finding.
// Input: sections separated by a line "%%\n": run.lock, the name of a temporary (NAME.tmp.PID, '/' and NUL
// dropped), fields/index.json, fields/a.npy (also fields/a.err.npy).
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/npy.hpp"
#include "io/run_lock.hpp"

namespace {

std::string_view next_section(std::string_view& rest) {
  const auto at = rest.find("%%\n");
  const std::string_view s = rest.substr(0, at);
  rest = at == std::string_view::npos ? std::string_view() : rest.substr(at + 3);
  return s;
}

void put(const std::string& path, std::string_view bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The folder of this process, emptied for each input: in /dev/shm when there is one (on a disk folder the
// target ran 15× slower, about 90 inputs a second), else $TMPDIR or /tmp. Removed at exit.
const std::string& scratch() {
  static const std::string dir = [] {
    const char* t = std::getenv("TMPDIR");
    const std::string base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (t && *t ? t : "/tmp");
    return base + "/vb_fuzz_runfolder." + std::to_string(::getpid());
  }();
  static const bool cleanup = std::atexit([] {
                                std::error_code ec;
                                std::filesystem::remove_all(dir, ec);
                              }) == 0;
  (void)cleanup;
  return dir;
}

// The stale-lock note goes to stderr once per input: silenced while the lock is taken (a sanitizer's report
// in there is lost, but libFuzzer still saves the input that crashed).
struct QuietStderr {
  int saved = ::dup(2);
  QuietStderr() {
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
      ::dup2(null, 2);
      ::close(null);
    }
  }
  ~QuietStderr() {
    if (saved >= 0) {
      ::dup2(saved, 2);
      ::close(saved);
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  const std::string_view lock = next_section(rest), tmp_name = next_section(rest), index = next_section(rest),
                         npy = next_section(rest);
  const std::string dir = scratch();
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir + "/fields", ec);
  std::filesystem::create_directories(dir + "/checkpoint", ec);
  put(dir + "/run.lock", lock);
  std::string name;
  for (const char c : tmp_name)
    if (c != '/' && c != '\0' && name.size() < 200) name += c;
  if (!name.empty() && name != "." && name != "..") {
    put(dir + "/" + name, "partial");
    put(dir + "/checkpoint/" + name, "partial");
  }
  put(dir + "/fields/index.json", index);
  put(dir + "/fields/a.npy", npy);
  put(dir + "/fields/a.err.npy", npy);

  try {
    const QuietStderr quiet;
    const vb::io::RunLock held(dir);
  } catch (const vb::Error&) {
  }
  try {
    vb::io::remove_stale_temporaries(dir);
  } catch (const vb::Error&) {
  }
  try {
    for (const vb::Field& f : vb::io::read_fields(dir)) {
      std::size_t n = 1;
      for (const std::size_t s : f.shape()) n *= s;
      if (f.value.size() != (f.axes.empty() ? 1 : n) ||
          (!f.error.empty() && f.error.size() != f.value.size()))
        std::abort();  // the arrays match the axes the index gives
    }
  } catch (const vb::Error&) {
  }
  try {
    std::vector<std::size_t> shape;
    const auto v = vb::io::decode_npy(std::vector<unsigned char>(npy.begin(), npy.end()), shape, "fuzz.npy");
    std::size_t n = 1;
    for (const std::size_t s : shape) n *= s;
    if (v.size() != n) std::abort();
  } catch (const vb::Error&) {
  }
  return 0;
}
