// MpirunRanks: the launcher's environment variables.
#include "distributed/launch.h"

#include <cstdlib>
#include <initializer_list>

namespace alight::distributed {

int MpirunRanks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name)) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  return 1;
}

bool BuiltWithMpi() {
#ifdef ALIGHT_HAVE_MPI
  return true;
#else
  return false;
#endif
}

const char* MpirunWithoutMpiError() {
  if (BuiltWithMpi() || MpirunRanks() <= 1) return "";
  return "started by mpirun with several ranks, but this build of alight has no MPI: install libopenmpi-dev "
         "(scripts/setup does) and rebuild (cmake -DALIGHT_MPI=ON); docs/scaling.md";
}

}  // namespace alight::distributed
