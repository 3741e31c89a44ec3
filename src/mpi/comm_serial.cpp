// The process group without MPI (OpenMPI not found at configure time): always a job of one rank.
#include <cstdio>

#include "core/error.hpp"
#include "mpi/comm.hpp"

namespace vb::mpi {

bool mpi_compiled() {
  return false;
}

Comm& Comm::world() {
  static Comm c;
  return c;
}
void Comm::finalize() {}
void Comm::send(int, int, const std::vector<unsigned char>&) {
  throw Error("MPI: send in a job of one rank");
}
std::optional<Message> Comm::poll(int) {
  return std::nullopt;
}
Message Comm::receive(int, int) {
  throw Error("MPI: receive in a job of one rank");
}
std::vector<std::uint64_t> Comm::all_gather(std::uint64_t value) {
  return {value};
}
bool Comm::any(bool flag) {
  return flag;
}
void Comm::barrier() {}
void Comm::abort(int, const std::string& message) {
  std::fprintf(stderr, "vibrobed: %s\n", message.c_str());
  std::fflush(stderr);
}

}  // namespace vb::mpi
