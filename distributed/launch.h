// Whether this process was started by mpirun (Open MPI, MPICH, Slurm's PMI), read from the
// launcher's environment; needs no MPI, so a build without it can say clearly that it has none.
#pragma once

namespace alight::distributed {

/// The world size the launcher announced (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_SIZE), 1 if none.
int MpirunRanks();
/// Whether this build has MPI (cmake -DALIGHT_MPI; docs/scaling.md).
bool BuiltWithMpi();
/// Without MPI in the build: under mpirun with more than one rank, the one-line error to stop with;
/// else empty.
const char* MpirunWithoutMpiError();

}  // namespace alight::distributed
