#include "pipeline/ensemble_protocol.hpp"

#include <unistd.h>

#include <chrono>
#include <thread>

#include "core/bytes.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {
namespace {

std::vector<unsigned char> saved_bytes(const stats::StatsSet& st) {
  ByteWriter w;
  st.save(w);
  return std::move(w.data());
}

// One replica's statistics on the wire: u32 replica index, u64 length, the saved StatsSet.
std::vector<unsigned char> stats_message(int r, const std::vector<unsigned char>& saved) {
  ByteWriter w;
  w.put<std::uint32_t>(static_cast<std::uint32_t>(r));
  w.put_vec(saved);
  return std::move(w.data());
}

// A rank's last word on the wire: u8 interrupted, u32 count, then each of its replicas' final statistics.
std::vector<unsigned char> final_message(bool interrupted, std::span<const int> mine,
                                         const ReplicaResults& res) {
  ByteWriter w;
  w.put<std::uint8_t>(interrupted);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(mine.size()));
  for (std::size_t i = 0; i < mine.size(); ++i) {
    w.put<std::uint32_t>(static_cast<std::uint32_t>(mine[i]));  // as stats_message
    w.put_vec(saved_bytes(res.runs[i].set));
  }
  return std::move(w.data());
}

// Rank 0's verdict on the wire: i32, the exit status.
std::vector<unsigned char> verdict_message(int verdict) {
  ByteWriter w;
  w.put<std::int32_t>(verdict);
  return std::move(w.data());
}

}  // namespace

stats::StatsSet load_saved_stats(const std::vector<unsigned char>& b, const std::string& what) {
  ByteReader r(b.data(), b.size(), what);
  return stats::StatsSet::load(r);
}

void EnsembleProtocol::check_same_job(const scene::SceneDef& s, int replicas, const std::string& dir,
                                      bool resume) {
  Hasher h;
  h.value(scene::physics_hash(s));
  h.value(s.cycles);
  h.value(replicas);
  h.text(dir);
  h.value(resume);
  const auto all = comm_.all_gather(h.digest());
  for (int k = 1; k < comm_.size(); ++k)
    if (all[k] != all[0])
      throw Error("rank " + std::to_string(k) +
                  " of this MPI job was given another scene, length, --replicas, "
                  "--out or --resume than rank 0: every rank must run the same command");
}

std::vector<std::uint64_t> EnsembleProtocol::hosts() {
  char host_name[256] = {0};
  gethostname(host_name, sizeof host_name - 1);
  Hasher hh;
  hh.text(host_name);
  return comm_.all_gather(hh.digest());
}

void EnsembleProtocol::keep(int replica, const stats::StatsSet& st) {
  std::vector<unsigned char> b = saved_bytes(st);
  std::lock_guard<std::mutex> lock(fresh_mutex_);
  fresh_[replica] = std::move(b);
}

bool EnsembleProtocol::forward() {
  std::map<int, std::vector<unsigned char>> fresh;
  {
    std::lock_guard<std::mutex> lock(fresh_mutex_);
    fresh.swap(fresh_);
  }
  bool got = false;
  for (auto& [r, b] : fresh) {
    if (comm_.rank() == 0) {
      latest_[r] = std::move(b);
      got = true;
    } else {
      comm_.send(0, kTagSnapshot, stats_message(r, b));
    }
  }
  if (comm_.rank() != 0) return false;
  while (auto msg = comm_.poll(kTagSnapshot)) {
    ByteReader rd(msg->bytes.data(), msg->bytes.size(),
                  "a replica's statistics from rank " + std::to_string(msg->source));
    const int r = static_cast<int>(rd.get<std::uint32_t>());
    latest_[r] = rd.get_vec<unsigned char>();
    got = true;
  }
  return got;
}

int EnsembleProtocol::send_final(bool interrupted, std::span<const int> mine, const ReplicaResults& res) {
  comm_.send(0, kTagFinal, final_message(interrupted, mine, res));
  const mpi::Message v = comm_.receive(0, kTagVerdict);
  ByteReader rv(v.bytes.data(), v.bytes.size(), "rank 0's verdict");
  return rv.get<std::int32_t>();
}

bool EnsembleProtocol::collect_finals(bool interrupted, std::span<const int> mine,
                                      const ReplicaResults& res) {
  bool any_interrupted = interrupted;
  for (std::size_t i = 0; i < mine.size(); ++i) latest_[mine[i]] = saved_bytes(res.runs[i].set);
  for (int left = comm_.size() - 1; left > 0;) {
    forward();  // late snapshots: drained, and replaced by the finals
    if (auto msg = comm_.poll(kTagFinal)) {
      ByteReader rd(msg->bytes.data(), msg->bytes.size(),
                    "final statistics from rank " + std::to_string(msg->source));
      any_interrupted = any_interrupted || rd.get<std::uint8_t>() != 0;
      const auto count = rd.get<std::uint32_t>();
      for (std::uint32_t q = 0; q < count; ++q) {
        const int r = static_cast<int>(rd.get<std::uint32_t>());
        latest_[r] = rd.get_vec<unsigned char>();
      }
      --left;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  return any_interrupted;
}

void EnsembleProtocol::send_verdict(int verdict) {
  const std::vector<unsigned char> m = verdict_message(verdict);
  for (int k = 1; k < comm_.size(); ++k) comm_.send(k, kTagVerdict, m);
}

}  // namespace vb::pipeline
