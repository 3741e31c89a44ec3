#pragma once
// A member of a replica set: replica `index` of `of`, seeded replica_seed(base_seed, index)
// (pipeline/resolved.hpp). Runs made by `--replicas N`, by the ranks of an MPI job, or one by one as
// array-job members (`--replica K
// --of N`) carry it in their checkpoint (section "replica") and summary, so that `vibrobed merge` can join a
// set in replica order — the same order, and so the same floating-point sums, however the members were run —
// and refuse a set with a member missing or given twice.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/bytes.hpp"

namespace vb::pipeline {

struct ReplicaTag {
  int index = 0;
  int of = 1;
  std::uint64_t base_seed = 0;

  std::vector<unsigned char> bytes() const {
    ByteWriter w;
    w.put<std::uint32_t>(1);
    w.put<std::int32_t>(index);
    w.put<std::int32_t>(of);
    w.put(base_seed);
    return w.data();
  }
  static ReplicaTag from(ByteReader& r) {
    if (r.get<std::uint32_t>() != 1) r.fail("unknown replica tag version");
    ReplicaTag t;
    t.index = r.get<std::int32_t>();
    t.of = r.get<std::int32_t>();
    t.base_seed = r.get<std::uint64_t>();
    if (t.of < 1 || t.index < 0 || t.index >= t.of) r.fail("replica tag out of range");
    return t;
  }
  nlohmann::json json() const { return {{"index", index}, {"of", of}, {"base_seed", base_seed}}; }
  bool operator==(const ReplicaTag&) const = default;
};

}  // namespace vb::pipeline
