#pragma once
// The process group of an ensemble: one process (no MPI, or a plain start) or the ranks of an MPI job
// (`mpirun -np N vibrobed …`). Only the app uses it, from the main thread of each rank (MPI_THREAD_FUNNELED:
// the replicas' threads never call MPI).
//
// Messages are whole byte buffers with a tag; there is no shared state. Without MPI compiled in (OpenMPI not
// found at configure time) every function behaves as for a job of one rank, and `mpi_compiled()` says so.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vb::mpi {

bool mpi_compiled();

// True when this process was started by an MPI launcher (OpenMPI's, or a PMI/PMIx process manager such as
// Slurm's srun): then the job must be joined with `init`, and a plain run must refuse what only one process
// may do.
bool launched_by_mpi();

struct Message {
  int source = 0;
  int tag = 0;
  std::vector<unsigned char> bytes;
};

class Comm {
 public:
  // Joins the MPI job when launched by one (MPI_Init_thread, FUNNELED), else a job of one rank.
  static Comm& world();
  // Leaves the job (MPI_Finalize) if it was joined; further calls act as for one rank.
  static void finalize();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool parallel() const { return size_ > 1; }

  // Blocking send of `bytes` to rank `dest` with `tag`.
  void send(int dest, int tag, const std::vector<unsigned char>& bytes);
  // A waiting message with `tag` (from any rank), without blocking; none if there is none.
  std::optional<Message> poll(int tag);
  // Blocks for the next message with `tag` from `source` (−1: any rank).
  Message receive(int source, int tag);
  // Every rank's value, in rank order.
  std::vector<std::uint64_t> all_gather(std::uint64_t value);
  // The logical OR of every rank's flag.
  bool any(bool flag);
  void barrier();
  // Ends every rank of the job with `code` after writing `message` (one line, "rank k: …") to stderr. Returns
  // only in a job of one rank, which the caller then ends itself.
  void abort(int code, const std::string& message);

 private:
  Comm() = default;
  int rank_ = 0, size_ = 1;
  bool joined_ = false;
};

}  // namespace vb::mpi
