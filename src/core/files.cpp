#include "core/files.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/error.hpp"

namespace vb {

std::string read_regular_file(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw Error("cannot read " + what + " " + path + ": " +
                (errno == ENOENT ? std::string("no such file") : std::string(std::strerror(errno))) +
                "; check the path");
  if (S_ISDIR(st.st_mode)) throw Error("cannot read " + what + " " + path + ": it is a folder; give a file");
  if (!S_ISREG(st.st_mode))
    throw Error("cannot read " + what + " " + path +
                ": not a regular file (a device, pipe or socket); give a file");
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    throw Error("cannot read " + what + " " + path + ": " + std::to_string(st.st_size) +
                " bytes, more than the " + std::to_string(max_bytes) + " a " + what + " may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + what + " " + path + ": " + std::strerror(errno));
  std::string out(static_cast<std::size_t>(st.st_size), '\0');
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  if (in.gcount() != static_cast<std::streamsize>(out.size()))
    throw Error("cannot read " + what + " " + path + ": it changed while being read");
  return out;
}

}  // namespace vb
