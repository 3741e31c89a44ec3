#include <cstdlib>

#include "mpi/comm.hpp"

namespace vb::mpi {

bool launched_by_mpi() {
  // OpenMPI's mpirun/orterun, and the PMI/PMIx process managers (srun, Hydra) that start MPI ranks.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace vb::mpi
