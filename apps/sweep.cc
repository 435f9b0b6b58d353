// alight sweep: every point of a grid of train or eval options, each as its own `alight` process, the
// points dealt over MPI ranks (or --rank/--ranks, e.g. a Slurm array), done points skipped on a
// rerun, and a summary (sweep.json, atomic) of them all (docs/scaling.md).
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "apps/commands.h"
#include "apps/sweep_grid.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#ifdef ALIGHT_HAVE_MPI
#include "distributed/mpi_world.h"
#endif

extern char** environ;

namespace alight::apps {

namespace {

std::string Quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

std::string StatusPath(const SweepPoint& p) { return (std::filesystem::path(p.dir) / "status.json").string(); }

/// A point's recorded exit code and wall time, if it ran to the end.
bool ReadStatus(const SweepPoint& p, int* exit_code, double* wall_s) {
  std::ifstream in(StatusPath(p));
  if (!in) return false;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return std::sscanf(text.c_str(), "{\"exit\": %d, \"wall_s\": %lf", exit_code, wall_s) == 2;
}

/// Runs one point as `alight ARGS`, its output in dir/log.txt, as a plain process: the launcher's
/// variables are left out of its environment, so it is no MPI rank. Returns its exit code.
int RunPoint(const std::string& self, const SweepPoint& p) {
  std::filesystem::create_directories(p.dir);
  const std::string log = (std::filesystem::path(p.dir) / "log.txt").string();
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v = *e;
    if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMI_", 0) == 0 || v.rfind("PMIX_", 0) == 0) continue;
    env.push_back(v);
  }
  std::vector<char*> argv = {const_cast<char*>(self.c_str())}, envp;
  for (const auto& a : p.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (auto& v : env) envp.push_back(v.data());
  envp.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("sweep: fork failed: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    if (std::freopen(log.c_str(), "w", stdout) == nullptr) _exit(126);
    dup2(fileno(stdout), fileno(stderr));
    execve("/proc/self/exe", argv.data(), envp.data());  // this build, even if its file was replaced since
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// sweep.json: every point with its values, arguments and state (done, failed, pending).
std::string SummaryJson(const SweepGrid& g, const std::vector<SweepPoint>& points, int* done, int* failed) {
  std::ostringstream o;
  o << "{\n  \"report\": \"alight sweep\",\n  \"sweep\": " << Quote(g.source)
    << ",\n  \"command\": " << Quote(g.command) << ",\n  \"axes\": [";
  for (size_t a = 0; a < g.axes.size(); ++a) o << (a ? ", " : "") << Quote(g.axes[a].first);
  o << "],\n  \"points\": [\n";
  *done = *failed = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const SweepPoint& p = points[i];
    int code = 0;
    double wall = 0.0;
    const bool ran = ReadStatus(p, &code, &wall);
    const char* state = !ran ? "pending" : code == 0 ? "done" : "failed";
    *done += ran && code == 0;
    *failed += ran && code != 0;
    o << "    {\"point\": " << p.index << ", \"dir\": " << Quote(p.dir) << ", \"values\": [";
    for (size_t a = 0; a < p.values.size(); ++a) o << (a ? ", " : "") << Quote(p.values[a]);
    o << "], \"state\": \"" << state << "\"";
    if (ran) o << ", \"exit\": " << code << ", \"wall_s\": " << wall;
    o << ", \"result\": "
      << Quote((std::filesystem::path(p.dir) / (g.command == "train" ? "policy.yaml" : "report.json")).string()) << "}"
      << (i + 1 < points.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
  return o.str();
}

}  // namespace

int RunSweep(int argc, char** argv) {
  CLI::App app(
      "Runs every point of a grid of `alight train` or `alight eval` options (a sweep file, "
      "docs/scaling.md), each as its own process; under mpirun the points are dealt over the ranks. "
      "Points already done are skipped, so a killed sweep continues where it stopped.",
      "sweep");
  std::string file;
  bool dry_run = false;
  int rank = -1, ranks = -1;
  app.add_option("file", file, "sweep file (YAML)")->required();
  app.add_flag("--dry-run", dry_run, "print the points' command lines and stop");
  app.add_option("--rank", rank, "this process's share (without MPI, e.g. $SLURM_ARRAY_TASK_ID)");
  app.add_option("--ranks", ranks, "the number of shares (with --rank)");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  const SweepGrid grid = LoadSweepGrid(file);
  const std::vector<SweepPoint> points = SweepPoints(grid);

  bool mpi = false;
#ifdef ALIGHT_HAVE_MPI
  mpi = distributed::MpiWorld::active();
  if (mpi) rank = distributed::MpiWorld::rank(), ranks = distributed::MpiWorld::size();
#endif
  if (!mpi && (rank >= 0) != (ranks >= 1))
    throw common::InputError("--rank and --ranks go together (--rank " + std::to_string(rank) + ", --ranks " +
                             std::to_string(ranks) + ")");
  if (ranks < 1) rank = 0, ranks = 1;
  if (rank < 0 || rank >= ranks)
    throw common::InputError("--rank (" + std::to_string(rank) + ") must be in [0, --ranks " + std::to_string(ranks) +
                             ")");
  if (dry_run) {
    for (const auto& p : points) {
      std::printf("point %d (rank %d):", p.index, p.index % ranks);
      for (const auto& a : p.args) std::printf(" %s", a.c_str());
      std::printf("\n");
    }
    return kExitOk;
  }

  std::error_code ec;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw std::runtime_error("sweep: cannot find the alight executable (/proc/self/exe)");
  std::filesystem::create_directories(grid.out);
  for (const auto& p : points) {
    if (p.index % ranks != rank) continue;
    int code = 0;
    double wall = 0.0;
    if (ReadStatus(p, &code, &wall) && code == 0) {
      std::printf("sweep: point %d done before (%s), skipped\n", p.index, p.dir.c_str());
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    code = RunPoint(self, p);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char status[96];
    std::snprintf(status, sizeof status, "{\"exit\": %d, \"wall_s\": %.3f, \"rank\": %d}\n", code, wall, rank);
    common::WriteFileAtomic(StatusPath(p), status);
    std::printf("sweep: point %d (rank %d) %s in %.1f s: %s/log.txt\n", p.index, rank,
                code == 0 ? "done" : ("failed (exit " + std::to_string(code) + ")").c_str(), wall, p.dir.c_str());
    std::fflush(stdout);
  }
#ifdef ALIGHT_HAVE_MPI
  if (mpi) distributed::MpiWorld::Barrier();
#endif
  if (rank != 0 && mpi) return kExitOk;
  int done = 0, failed = 0;
  const std::string summary = (std::filesystem::path(grid.out) / "sweep.json").string();
  common::WriteFileAtomic(summary, SummaryJson(grid, points, &done, &failed));
  std::printf("sweep: %d of %zu points done, %d failed, %zu pending: %s\n", done, points.size(), failed,
              points.size() - done - failed, summary.c_str());
  return failed > 0 ? kExitRunEnded : kExitOk;
}

}  // namespace alight::apps
