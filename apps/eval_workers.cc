// EvaluateRendered (worker processes, or this process on one thread) and `alight eval-worker`.
#include "apps/eval_workers.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "apps/cli.h"
#include "apps/commands.h"
#include "apps/pilots.h"
#include "apps/rendered_cameras.h"
#include "common/input_error.h"
#include "learning/trial_line.h"

extern char** environ;

namespace alight::apps {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDoneMarker = "episode-done";

std::string JoinIndices(const std::vector<std::uint64_t>& v) {
  std::string out;
  for (std::uint64_t i : v) out += (out.empty() ? "" : ",") + std::to_string(i);
  return out;
}

std::vector<std::uint64_t> ParseIndices(const std::string& s) {
  std::vector<std::uint64_t> out;
  size_t at = 0;
  while (at < s.size()) {
    const size_t comma = std::min(s.find(',', at), s.size());
    const std::string item = s.substr(at, comma - at);
    char* end = nullptr;
    const unsigned long long v = std::strtoull(item.c_str(), &end, 10);
    if (item.empty() || item[0] == '-' || end != item.c_str() + item.size())
      throw common::InputError("eval-worker: --episodes (" + item + ") must be comma-separated episode indices");
    out.push_back(v);
    at = comma + 1;
  }
  return out;
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("rendered evaluation: cannot find this program (/proc/self/exe): " + ec.message());
  return self.string();
}

// The worker's environment: ours, with llvmpipe drawing on the worker's thread unless the user chose.
std::vector<std::string> WorkerEnvironment() {
  std::vector<std::string> env;
  bool has_lp = false;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    env.emplace_back(*e);
    has_lp = has_lp || env.back().rfind("LP_NUM_THREADS=", 0) == 0;
  }
  if (!has_lp) env.emplace_back("LP_NUM_THREADS=0");
  return env;
}

struct Worker {
  pid_t pid = -1;
  std::vector<std::uint64_t> share;
  std::string file;
};

pid_t Spawn(const std::vector<std::string>& args, const std::vector<std::string>& env) {
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = -1;
  // This very program, not the file now at its path: a rebuild during a long run would leave the path
  // deleted (ENOENT) or pointing at another build. /proc/self/exe keeps the running image's file.
  const int rc = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), envp.data());
  if (rc != 0)
    throw std::runtime_error("rendered evaluation: cannot start a worker: " + std::string(std::strerror(rc)));
  return pid;
}

// The episodes of the worker's file that it finished (each one's lines, then its done marker).
std::map<std::uint64_t, std::vector<learning::TrialResult>> ReadFinished(const std::string& file) {
  std::map<std::uint64_t, std::vector<learning::TrialResult>> finished;
  std::ifstream in(file);
  std::vector<learning::TrialResult> pending;
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // a last line without its newline: the worker died writing it
    if (line.rfind(kDoneMarker, 0) == 0) {
      if (!pending.empty()) finished[pending.front().episode] = std::move(pending);
      pending.clear();
    } else {
      pending.push_back(learning::ParseTrialLine(line));
    }
  }
  return finished;
}

std::string DescribeStatus(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    return "signal " + std::to_string(sig) + (name != nullptr ? std::string(" (") + name + ")" : "");
  }
  return "exit code " + std::to_string(WEXITSTATUS(status));
}

std::vector<learning::TrialResult> EvaluateInWorkers(const std::string& scenario, const std::string& pilot,
                                                     const learning::EvalOptions& o, double processing,
                                                     const std::vector<std::uint64_t>& indices) {
  static std::atomic<int> runs{0};
  const fs::path dir =
      fs::temp_directory_path() / ("alight-eval-" + std::to_string(getpid()) + "-" + std::to_string(runs++));
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{dir};

  const int count = std::min<int>(o.threads, static_cast<int>(indices.size()));
  std::vector<std::vector<std::uint64_t>> shares(count);
  for (size_t k = 0; k < indices.size(); ++k) shares[k % count].push_back(indices[k]);
  const std::string self = SelfPath();
  const std::vector<std::string> env = WorkerEnvironment();
  std::map<std::uint64_t, std::vector<learning::TrialResult>> done;
  int file_number = 0;
  for (int attempt = 0; attempt < 2 && !shares.empty(); ++attempt) {
    std::vector<Worker> workers;
    try {
      for (auto& share : shares) {
        Worker w;
        w.share = share;
        w.file = (dir / ("worker-" + std::to_string(file_number++) + ".trials")).string();
        char exact[40];  // the latency exactly (std::to_string keeps 6 decimals)
        std::snprintf(exact, sizeof exact, "%.17g", processing);
        std::vector<std::string> args = {self,
                                         "eval-worker",
                                         scenario,
                                         pilot,
                                         "--episodes",
                                         JoinIndices(share),
                                         "--first-episode",
                                         std::to_string(o.first_episode),
                                         "--trajectories",
                                         std::to_string(o.trajectories),
                                         "--processing-latency",
                                         exact,
                                         "--out",
                                         w.file,
                                         "--attempt",
                                         std::to_string(attempt)};
        if (o.seed) args.insert(args.end(), {"--seed", std::to_string(*o.seed)});
        w.pid = Spawn(args, env);
        workers.push_back(std::move(w));
      }
    } catch (...) {
      for (const Worker& w : workers) {
        kill(w.pid, SIGTERM);
        waitpid(w.pid, nullptr, 0);
      }
      throw;
    }
    std::vector<std::vector<std::uint64_t>> again;
    std::string failure;
    for (const Worker& w : workers) {
      int status = 0;
      while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {}
      const auto finished = ReadFinished(w.file);
      std::vector<std::uint64_t> missing;
      for (std::uint64_t e : w.share) {
        const auto it = finished.find(e);
        if (it != finished.end())
          done[e] = it->second;
        else
          missing.push_back(e);
      }
      const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (clean && missing.empty()) continue;
      if (WIFEXITED(status) && !clean) {  // an error it reported itself (on stderr)
        failure = scenario + ": a rendered evaluation worker failed (" + DescribeStatus(status) + ")";
        continue;
      }
      if (missing.empty()) continue;
      if (attempt == 1 || clean) {
        failure = scenario + ": a rendered evaluation worker ended (" + DescribeStatus(status) + ") before episodes " +
                  JoinIndices(missing) + (attempt == 1 ? ", twice" : "");
        continue;
      }
      std::fprintf(stderr,
                   "alight eval: a rendered worker ended (%s) after %zu of %zu episodes; flying the other %zu again\n",
                   DescribeStatus(status).c_str(), w.share.size() - missing.size(), w.share.size(), missing.size());
      again.push_back(std::move(missing));
    }
    if (!failure.empty()) throw std::runtime_error(failure);
    shares = std::move(again);
  }
  std::vector<learning::TrialResult> all;
  for (std::uint64_t e : indices)
    for (auto& t : done.at(e)) all.push_back(std::move(t));
  return all;
}

}  // namespace

std::vector<learning::TrialResult> EvaluateRendered(const std::string& scenario, const std::string& pilot,
                                                    const learning::EvalOptions& options, double processing) {
  std::vector<std::uint64_t> indices = options.episode_list;
  if (indices.empty())
    for (int k = 0; k < options.episodes; ++k) indices.push_back(options.first_episode + static_cast<std::uint64_t>(k));
  if (options.threads > 1 && indices.size() > 1)
    return EvaluateInWorkers(scenario, pilot, options, processing, indices);
  learning::EvalOptions o = options;
  o.episode_list = indices;
  o.threads = 1;
  o.attach = RenderedCameras(processing);
  o.processing_delay = processing;
  return learning::Evaluate(scenario, MakePilotFactory(pilot), o);
}

int RunEvalWorker(int argc, char** argv) {
  // Dies with the evaluation that started it.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  CLI::App app("internal: flies a share of a rendered evaluation's episodes (apps/eval_workers.h)", "eval-worker");
  std::string scenario, pilot, episodes, out;
  std::uint64_t first_episode = 0;
  int trajectories = 0;
  std::optional<std::uint64_t> seed;
  double processing = 0.01;
  app.add_option("scenario", scenario)->required();
  app.add_option("pilot", pilot)->required();
  app.add_option("--episodes", episodes)->required();
  app.add_option("--first-episode", first_episode);
  app.add_option("--trajectories", trajectories);
  app.add_option("--seed", seed);
  app.add_option("--processing-latency", processing);
  app.add_option("--out", out)->required();
  int attempt = 0;
  app.add_option("--attempt", attempt);
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  learning::EvalOptions o;
  o.episode_list = ParseIndices(episodes);
  o.first_episode = first_episode;
  o.trajectories = trajectories;
  o.seed = seed;
  o.threads = 1;
  o.attach = RenderedCameras(processing);
  o.processing_delay = processing;
  const int fd = open(out.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw common::InputError(out + ": cannot open for writing (" + std::strerror(errno) + ")");
  // Each episode in one write: its trials, then its done marker (a worker that dies mid-episode leaves
  // no marker, and the episode is flown again).
  // For the tests: a first-attempt worker that dies (SIGKILL) after this many episodes.
  const char* dies_after = std::getenv("ALIGHT_TEST_WORKER_DIES_AFTER");
  const long long die_after = dies_after != nullptr && attempt == 0 ? std::atoll(dies_after) : -1;
  long long written = 0;
  o.on_episode = [fd, die_after, &written](const std::vector<learning::TrialResult>& trials) {
    std::string text;
    for (const auto& t : trials) text += learning::TrialLine(t) + "\n";
    text += std::string(kDoneMarker) + "\n";
    const char* p = text.data();
    size_t left = text.size();
    while (left > 0) {
      const ssize_t n = write(fd, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw std::runtime_error("eval-worker: cannot write its trials (" + std::string(std::strerror(errno)) + ")");
      p += n;
      left -= static_cast<size_t>(n);
    }
    if (++written == die_after) raise(SIGKILL);
  };
  learning::Evaluate(scenario, MakePilotFactory(pilot), o);
  close(fd);
  return kExitOk;
}

}  // namespace alight::apps
