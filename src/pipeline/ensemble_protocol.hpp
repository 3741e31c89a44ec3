#pragma once
// The messages between the ranks of an ensemble job (`vibrobed run --replicas N`, spread over an MPI job's
// ranks, or a job of one rank): that every rank runs the same job, which machine each is on, each replica's
// statistics after its checkpoints (rank 0's partial merges), every rank's last word (its replicas' final
// statistics, or that it was interrupted) and rank 0's verdict, the exit status of every rank.
#include <cstdint>
#include <map>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "mpi/comm.hpp"
#include "pipeline/run.hpp"
#include "scene/scene_def.hpp"
#include "stats/stats_set.hpp"

namespace vb::pipeline {

class EnsembleProtocol {
 public:
  explicit EnsembleProtocol(mpi::Comm& comm) : comm_(comm) {}

  // Collective: throws vb::Error (on every rank) unless every rank was given the same physics, length,
  // replica count, folder and resume.
  void check_same_job(const scene::SceneDef& s, int replicas, const std::string& dir, bool resume);
  // Collective: which machine each rank is on (a hash of its host name), by rank.
  std::vector<std::uint64_t> hosts();

  // On a replica's thread after each of its checkpoints: its statistics, until forward hands them on.
  void keep(int replica, const stats::StatsSet& st);
  // Hands this process's fresh statistics to rank 0 (rank 0 keeps its own, and receives the others'); true
  // when rank 0 got something new.
  bool forward();

  // A rank other than 0, its replicas (`mine`) done: its last word to rank 0, then rank 0's verdict,
  // returned.
  int send_final(bool interrupted, std::span<const int> mine, const ReplicaResults& res);
  // Rank 0, its own replicas done: theirs and every other rank's final statistics (late snapshots drained
  // and replaced by them); true when some replica was interrupted.
  bool collect_finals(bool interrupted, std::span<const int> mine, const ReplicaResults& res);
  // Rank 0: the exit status to every other rank.
  void send_verdict(int verdict);

  // Rank 0: the latest statistics of each replica so far (a saved StatsSet, by replica).
  const std::map<int, std::vector<unsigned char>>& latest() const { return latest_; }

 private:
  static constexpr int kTagSnapshot = 11, kTagFinal = 12, kTagVerdict = 13;

  mpi::Comm& comm_;
  std::mutex fresh_mutex_;
  std::map<int, std::vector<unsigned char>> fresh_;   // this process's, not yet forwarded
  std::map<int, std::vector<unsigned char>> latest_;  // rank 0
};

// A StatsSet saved by a replica read back (`what` names it in errors).
stats::StatsSet load_saved_stats(const std::vector<unsigned char>& bytes, const std::string& what);

}  // namespace vb::pipeline
