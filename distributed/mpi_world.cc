// MpiWorld over Open MPI.
#include "distributed/mpi_world.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include <mpi.h>

#include "distributed/launch.h"

namespace alight::distributed {

namespace {
int g_rank = 0, g_size = 1;
bool g_started = false;
}  // namespace

void MpiWorld::Start(int* argc, char*** argv) {
  if (g_started || MpirunRanks() <= 1) return;
  MPI_Init(argc, argv);
  g_started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  std::atexit(&MpiWorld::Stop);
}

void MpiWorld::Stop() {
  if (!g_started) return;
  g_started = false;
  MPI_Finalize();
}

void MpiWorld::Barrier() {
  if (g_started) MPI_Barrier(MPI_COMM_WORLD);
}

int MpiWorld::rank() { return g_rank; }
int MpiWorld::size() { return g_size; }

void MpiWorld::Abort(const std::string& message, int code) {
  std::fprintf(stderr, "%s\n", message.c_str());
  std::fflush(stderr);
  if (g_started) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

std::vector<std::string> GatherToRoot(const std::string& mine) {
  if (!MpiWorld::active()) return {mine};
  const int size = MpiWorld::size();
  const long long length = static_cast<long long>(mine.size());
  std::vector<long long> lengths(MpiWorld::rank() == 0 ? size : 0);
  MPI_Gather(&length, 1, MPI_LONG_LONG, lengths.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::vector<int> counts, offsets;
  std::string all;
  if (MpiWorld::rank() == 0) {
    long long total = 0;
    for (long long l : lengths) {
      counts.push_back(static_cast<int>(l));
      offsets.push_back(static_cast<int>(total));
      total += l;
    }
    all.resize(total);
  }
  MPI_Gatherv(mine.data(), static_cast<int>(length), MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (MpiWorld::rank() == 0)
    for (int r = 0; r < size; ++r) out.push_back(all.substr(offsets[r], counts[r]));
  return out;
}

std::pair<int, int> Block(int count, int ranks, int rank) {
  const int base = count / ranks, extra = count % ranks;
  const int begin = rank * base + std::min(rank, extra);
  return {begin, begin + base + (rank < extra ? 1 : 0)};
}

}  // namespace alight::distributed
