#pragma once
// Reading a whole file that a user named: only regular files (a folder, a device such as /dev/zero or a pipe
// is refused before anything is read), and at most `max_bytes` of them, with a message naming the path.
#include <cstdint>
#include <string>

namespace vb {

// `what` names the file's role in messages, e.g. "scene file". Throws vb::Error when the path does not exist,
// is not a regular file, is larger than max_bytes or cannot be read.
std::string read_regular_file(const std::string& path, std::uint64_t max_bytes, const std::string& what);

}  // namespace vb
