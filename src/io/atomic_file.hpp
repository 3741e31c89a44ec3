#pragma once
// Files appear whole or not at all: write to a temporary name in the same folder, flush to disk, rename.
#include <string>
#include <string_view>
#include <vector>

namespace vb::io {

void write_file_atomic(const std::string& path, std::string_view bytes);
inline void write_file_atomic(const std::string& path, const std::vector<unsigned char>& bytes) {
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}
std::vector<unsigned char> read_file(const std::string& path);
bool file_exists(const std::string& path);
void make_dirs(const std::string& path);

}  // namespace vb::io
