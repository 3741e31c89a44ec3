#pragma once
// Files appear whole or not at all: write to a temporary name in the same folder, flush to disk, rename.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vb::io {

void write_file_atomic(const std::string& path, std::string_view bytes);
inline void write_file_atomic(const std::string& path, const std::vector<unsigned char>& bytes) {
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}
// A whole regular file (not a folder or device), at most max_bytes; `what` names it in messages.
std::vector<unsigned char> read_file(const std::string& path,
                                     std::uint64_t max_bytes = std::uint64_t{1} << 36,
                                     const std::string& what = "file");
// Removes the temporaries (NAME.tmp.PID) in `folder` that a writer killed mid-write left behind: only those
// whose process no longer exists. Call it while holding the folder's RunLock.
// Staging folders of that name (io::write_fields) are removed with what they hold.
void remove_stale_temporaries(const std::string& folder);
// The same in a run folder and every subfolder it writes (checkpoint/, fields/, figures/, frames/, export/…,
// `depth` levels down), not following links and leaving out subfolders that are runs of their own (they hold
// a run.lock: replicas/rK). RunLock calls it whenever it takes a folder.
void remove_stale_temporaries_of_run(const std::string& dir, int depth = 6);
bool file_exists(const std::string& path);
// Whether two paths name the same existing file (links and different spellings included).
bool same_file(const std::string& a, const std::string& b);
void make_dirs(const std::string& path);

}  // namespace vb::io
