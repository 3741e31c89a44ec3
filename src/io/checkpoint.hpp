#pragma once
// Versioned, checksummed checkpoint container: named sections of bytes (world state, run bookkeeping, and
// later accumulators), tagged with the physics hash of the scene that made it.
//
// Layout (little endian): "VIBROBED" | u32 format | u64 physics hash | u64 payload bytes | payload | u64
// FNV-1a of everything before it. Payload: u32 section count, then per section: name, u64 length, bytes.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vb::io {

struct Checkpoint {
  static constexpr std::uint32_t kFormat = 1;
  std::uint64_t physics_hash = 0;
  std::string physics_toml;  // the scene physics that made it, to name a mismatch
  std::vector<std::pair<std::string, std::vector<unsigned char>>> sections;

  const std::vector<unsigned char>* find(const std::string& name) const;
};

std::vector<unsigned char> encode_checkpoint(const Checkpoint& c);
// Throws vb::Error naming the file and the defect (truncated, bad checksum, unknown format).
Checkpoint decode_checkpoint(const std::vector<unsigned char>& bytes, const std::string& what);

void write_checkpoint(const std::string& path, const Checkpoint& c);
Checkpoint read_checkpoint(const std::string& path);

}  // namespace vb::io
