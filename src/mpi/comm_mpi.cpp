// The process group on OpenMPI (compiled when CMake finds MPI).
#include <mpi.h>

#include <cstdio>

#include "core/error.hpp"
#include "mpi/comm.hpp"

namespace vb::mpi {
namespace {
void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw Error(std::string("MPI: ") + what + " failed: " + std::string(text, len));
}
}  // namespace

bool mpi_compiled() {
  return true;
}

Comm& Comm::world() {
  static Comm c;
  static bool started = false;
  if (!started) {
    started = true;
    if (launched_by_mpi()) {
      int provided = 0;
      check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
      if (provided < MPI_THREAD_FUNNELED)
        throw Error(
            "MPI: this MPI library offers no thread support (MPI_THREAD_FUNNELED); the replicas of a rank "
            "run on threads");
      MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
      c.joined_ = true;
    }
  }
  return c;
}

void Comm::finalize() {
  Comm& c = world();
  if (!c.joined_) return;
  c.joined_ = false;
  MPI_Finalize();
  c.rank_ = 0;
  c.size_ = 1;
}

void Comm::send(int dest, int tag, const std::vector<unsigned char>& bytes) {
  if (!joined_) throw Error("MPI: send outside an MPI job");
  check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD),
        "MPI_Send");
}

namespace {
Message take(MPI_Status& st, int tag) {
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  Message m;
  m.source = st.MPI_SOURCE;
  m.tag = tag;
  m.bytes.resize(static_cast<std::size_t>(n));
  check(MPI_Recv(m.bytes.data(), n, MPI_BYTE, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  return m;
}
}  // namespace

std::optional<Message> Comm::poll(int tag) {
  if (!joined_) return std::nullopt;
  int flag = 0;
  MPI_Status st;
  check(MPI_Iprobe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
  if (!flag) return std::nullopt;
  return take(st, tag);
}

Message Comm::receive(int source, int tag) {
  if (!joined_) throw Error("MPI: receive outside an MPI job");
  MPI_Status st;
  check(MPI_Probe(source < 0 ? MPI_ANY_SOURCE : source, tag, MPI_COMM_WORLD, &st), "MPI_Probe");
  return take(st, tag);
}

std::vector<std::uint64_t> Comm::all_gather(std::uint64_t value) {
  std::vector<std::uint64_t> out(static_cast<std::size_t>(size_), value);
  if (!joined_) return out;
  check(MPI_Allgather(&value, 1, MPI_UINT64_T, out.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD), "MPI_Allgather");
  return out;
}

bool Comm::any(bool flag) {
  if (!joined_) return flag;
  int in = flag ? 1 : 0, out = 0;
  check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "MPI_Allreduce");
  return out != 0;
}

void Comm::barrier() {
  if (joined_) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

void Comm::abort(int code, const std::string& message) {
  std::fprintf(stderr, "vibrobed: rank %d of %d: %s\n", rank_, size_, message.c_str());
  std::fflush(stderr);
  if (joined_) MPI_Abort(MPI_COMM_WORLD, code);
}

}  // namespace vb::mpi
