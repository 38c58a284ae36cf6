// Command line: whether an MPI launcher started this process (read from its environment,
// so that a plain `decant ...` never initialises MPI). Header-only.
#pragma once

#include <cstdlib>

namespace decant::cli {

// Set by mpirun/mpiexec (Open MPI, MPICH's Hydra) and by srun with --mpi=pmix or pmi2.
inline bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (const char* v = std::getenv(name); v && *v) return true;
  return false;
}

}  // namespace decant::cli
