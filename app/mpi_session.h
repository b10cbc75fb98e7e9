// MPI for the commands that spread their work over ranks (breach ttc, breach db build).
#pragma once

#include <mpi.h>

#include <cstdlib>

namespace breach::app {

// MPI when the process was started by mpirun (OpenMPI's or a PMI launcher's variables): the runs
// of a sweep are dealt to the ranks round-robin and gathered on rank 0, which alone prints and
// writes; started otherwise, one process runs them all. The same runs give the same results
// either way (each run is deterministic).
struct MpiSession {
  bool active = false;
  int rank = 0, size = 1;
  MpiSession() {
    if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return;
    int init = 0;
    MPI_Initialized(&init);
    if (!init) MPI_Init(nullptr, nullptr);
    active = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() {
    if (active) MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// Waits for every rank (nothing without MPI).
inline void Barrier(const MpiSession& mpi) {
  if (mpi.active) MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace breach::app
