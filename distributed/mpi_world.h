// The MPI world of one `alight` process under mpirun (Open MPI): started only when the launcher's
// environment says so, so a plain `alight` never touches MPI. Plus what every distributed command
// needs: text gathered to rank 0 in rank order, and the block of a list a rank owns.
#pragma once

#include <string>
#include <vector>

namespace alight::distributed {

class MpiWorld {
 public:
  /// MPI_Init when launched by mpirun with more than one rank (else a world of one, no MPI calls).
  static void Start(int* argc, char*** argv);
  /// MPI_Finalize if started (called at exit).
  static void Stop();
  static int rank();
  static int size();
  static bool active() { return size() > 1; }
  /// MPI_Barrier (nothing in a world of one).
  static void Barrier();
  /// Ends every rank now with `code` (MPI_Abort), after this rank's message on stderr.
  [[noreturn]] static void Abort(const std::string& message, int code);
};

/// Rank 0 gets every rank's text, in rank order; the others get an empty list. Collective.
std::vector<std::string> GatherToRoot(const std::string& mine);

/// [begin, end) of rank `rank`'s block when `count` items are split over `ranks` in contiguous,
/// near-equal blocks (the first count % ranks blocks one longer).
std::pair<int, int> Block(int count, int ranks, int rank);

}  // namespace alight::distributed
