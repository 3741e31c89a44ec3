#include "io/checkpoint.hpp"

#include <cstring>

#include "core/bytes.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "io/atomic_file.hpp"

namespace vb::io {
namespace {
constexpr char kMagic[8] = {'V', 'I', 'B', 'R', 'O', 'B', 'E', 'D'};
}

const std::vector<unsigned char>* Checkpoint::find(const std::string& name) const {
  for (const auto& [n, b] : sections)
    if (n == name) return &b;
  return nullptr;
}

std::vector<unsigned char> encode_checkpoint(const Checkpoint& c) {
  // Written once into a buffer of the final size: a checkpoint carries the statistics' accumulators (tens of
  // MB), and every copy or doubling of it costs a page fault per 4 kB of fresh memory.
  std::size_t payload = 8 + c.physics_toml.size() + 4;
  for (const auto& [name, bytes] : c.sections) payload += 8 + name.size() + 8 + bytes.size();
  ByteWriter out;
  out.reserve(sizeof kMagic + sizeof Checkpoint::kFormat + 8 + 8 + payload + 8);
  for (char ch : kMagic) out.put(ch);
  out.put(Checkpoint::kFormat);
  out.put(c.physics_hash);
  out.put<std::uint64_t>(payload);
  out.put_str(c.physics_toml);
  out.put<std::uint32_t>(static_cast<std::uint32_t>(c.sections.size()));
  for (const auto& [name, bytes] : c.sections) {
    out.put_str(name);
    out.put_vec(bytes);
  }
  const auto& d = out.data();
  out.put(hash_bytes(d.data(), d.size()));
  return std::move(out.data());
}

Checkpoint decode_checkpoint(const std::vector<unsigned char>& bytes, const std::string& what) {
  const std::string where = "checkpoint " + what;
  if (bytes.size() < 36 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw Error(where + " is not a vibrobed checkpoint (bad header or truncated)");
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (hash_bytes(bytes.data(), bytes.size() - 8) != stored)
    throw Error(where +
                " is corrupt (checksum mismatch): it was truncated or damaged; it is left as it is. "
                "Start a new run in another --out folder, or restore the file from a copy");
  ByteReader r(bytes.data(), bytes.size() - 8, where);
  for (int i = 0; i < 8; ++i) r.get<char>();
  const auto format = r.get<std::uint32_t>();
  if (format != Checkpoint::kFormat)
    throw Error(where + " has format " + std::to_string(format) + "; this vibrobed reads format " +
                std::to_string(Checkpoint::kFormat));
  Checkpoint c;
  c.physics_hash = r.get<std::uint64_t>();
  const auto len = r.get<std::uint64_t>();
  if (len != bytes.size() - 8 - 28) r.fail("payload length does not match the file size");
  c.physics_toml = r.get_str();
  const auto n = r.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < n; ++i) {
    std::string name = r.get_str();
    c.sections.emplace_back(std::move(name), r.get_vec<unsigned char>());
  }
  if (!r.done()) r.fail("trailing bytes after the last section");
  return c;
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  write_file_atomic(path, encode_checkpoint(c));
}

Checkpoint read_checkpoint(const std::string& path) {
  return decode_checkpoint(read_file(path), path);
}

}  // namespace vb::io
