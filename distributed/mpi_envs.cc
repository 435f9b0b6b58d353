// MpiEnvGroup and ServeEnvs: a small message protocol over MPI point-to-point calls.
//
// Rank 0 sends a command (an int pair: kind, payload length) and its payload to every other rank,
// works on its own block meanwhile, then receives each rank's reply. Payloads are doubles (floats
// and flags convert to them exactly; seeds and episode indices travel as 64-bit integers).
#include "distributed/mpi_envs.h"

#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <mpi.h>

#include "distributed/mpi_world.h"

namespace alight::distributed {

namespace {

enum Command : int { kReset = 1, kStep, kDemo, kRelease, kStop };
constexpr int kTagCommand = 11, kTagPayload = 12, kTagReply = 13;
// Reply layout of one environment after a reset or step: reward, terminal, truncated, done, end
// reason, touched down, success, touchdown distance, then the observation and the privileged state.
constexpr int kEndFields = 8;

void SendCommand(int rank, Command c, const void* data, int count, MPI_Datatype type) {
  const int header[2] = {c, count};
  MPI_Send(header, 2, MPI_INT, rank, kTagCommand, MPI_COMM_WORLD);
  if (count > 0) MPI_Send(data, count, type, rank, kTagPayload, MPI_COMM_WORLD);
}

learning::EnvGroupSpec BlockSpec(const learning::EnvGroupSpec& spec, int rank) {
  const auto [begin, end] = Block(spec.count, MpiWorld::size(), rank);
  learning::EnvGroupSpec mine = spec;
  mine.count = end - begin;
  return mine;
}

/// One environment's state as the reply carries it.
void PackState(const learning::EnvGroup& g, int i, const learning::EnvStep& s, std::vector<double>* out) {
  const learning::EpisodeEnd e = g.end(i);
  out->insert(out->end(), {static_cast<double>(s.reward), double(s.terminal), double(s.truncated), double(g.done(i)),
                           static_cast<double>(static_cast<int>(e.reason)), double(e.touched_down), double(e.success),
                           e.touchdown_distance});
  const Eigen::VectorXf& o = g.observation(i);
  for (int k = 0; k < o.size(); ++k) out->push_back(o[k]);
  const Eigen::VectorXf x = g.privileged(i);
  for (int k = 0; k < x.size(); ++k) out->push_back(x[k]);
}

class MpiEnvGroup : public learning::EnvGroup {
 public:
  explicit MpiEnvGroup(const learning::EnvGroupSpec& spec) : spec_(spec), ranks_(MpiWorld::size()) {
    if (spec.count < ranks_)
      throw std::invalid_argument("--envs (" + std::to_string(spec.count) + ") must be at least the MPI ranks (" +
                                  std::to_string(ranks_) + ")");
    local_ = std::make_unique<learning::LocalEnvGroup>(BlockSpec(spec, 0));
    for (int r = 0; r < ranks_; ++r) begin_.push_back(Block(spec.count, ranks_, r).first);
    begin_.push_back(spec.count);
    obs_.assign(spec.count, Eigen::VectorXf::Zero(local_->observation_size()));
    privileged_.assign(spec.count, Eigen::VectorXf::Zero(learning::kPrivilegedSize));
    done_.assign(spec.count, 1);
    end_.resize(spec.count);
  }
  ~MpiEnvGroup() override {
    for (int r = 1; r < ranks_; ++r) SendCommand(r, kStop, nullptr, 0, MPI_DOUBLE);
  }

  int size() const override { return spec_.count; }
  learning::ObservationKind observation_kind() const override { return local_->observation_kind(); }
  int observation_size() const override { return local_->observation_size(); }
  int scenario_count() const override { return local_->scenario_count(); }

  void Reset(const std::vector<learning::ResetRequest>& requests) override {
    for (int r = 1; r < ranks_; ++r) {
      std::vector<std::uint64_t> p;
      for (int i = begin_[r]; i < begin_[r + 1]; ++i)
        p.insert(p.end(), {static_cast<std::uint64_t>(requests[i].scenario), requests[i].seed, requests[i].episode,
                           std::bit_cast<std::uint64_t>(requests[i].difficulty)});
      SendCommand(r, kReset, p.data(), static_cast<int>(p.size()), MPI_UINT64_T);
    }
    local_->Reset({requests.begin(), requests.begin() + begin_[1]});
    for (int i = 0; i < begin_[1]; ++i) CopyLocal(i);
    std::vector<learning::EnvStep> unused(spec_.count);
    ReceiveStates(std::vector<char>(spec_.count, 1), &unused);
  }

  void Step(const std::vector<char>& active, const Eigen::MatrixXf& actions, const std::vector<int>& column,
            std::vector<learning::EnvStep>* steps) override {
    for (int r = 1; r < ranks_; ++r) {
      std::vector<double> p;
      for (int i = begin_[r]; i < begin_[r + 1]; ++i) {
        p.push_back(active[i]);
        p.push_back(active[i] ? actions(0, column[i]) : 0.0);
        p.push_back(active[i] ? actions(1, column[i]) : 0.0);
      }
      SendCommand(r, kStep, p.data(), static_cast<int>(p.size()), MPI_DOUBLE);
    }
    const int m = begin_[1];
    std::vector<char> mine(active.begin(), active.begin() + m);
    std::vector<int> cols(column.begin(), column.begin() + m);
    std::vector<learning::EnvStep> local(m);
    local_->Step(mine, actions, cols, &local);
    for (int i = 0; i < m; ++i)
      if (active[i]) {
        (*steps)[i] = local[i];
        CopyLocal(i);
      }
    ReceiveStates(active, steps);
  }

  void DemoActions(const std::vector<char>& active, std::vector<Eigen::Vector2f>* actions) override {
    for (int r = 1; r < ranks_; ++r) {
      std::vector<double> p(active.begin() + begin_[r], active.begin() + begin_[r + 1]);
      SendCommand(r, kDemo, p.data(), static_cast<int>(p.size()), MPI_DOUBLE);
    }
    std::vector<Eigen::Vector2f> local(begin_[1]);
    local_->DemoActions({active.begin(), active.begin() + begin_[1]}, &local);
    for (int i = 0; i < begin_[1]; ++i)
      if (active[i]) (*actions)[i] = local[i];
    for (int r = 1; r < ranks_; ++r) {
      const int m = begin_[r + 1] - begin_[r];
      std::vector<double> reply(2 * m);
      MPI_Recv(reply.data(), 2 * m, MPI_DOUBLE, r, kTagReply, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      for (int k = 0; k < m; ++k)
        if (active[begin_[r] + k])
          (*actions)[begin_[r] + k] =
              Eigen::Vector2f(static_cast<float>(reply[2 * k]), static_cast<float>(reply[2 * k + 1]));
    }
  }

  const Eigen::VectorXf& observation(int i) const override { return obs_[i]; }
  Eigen::VectorXf privileged(int i) const override { return privileged_[i]; }
  bool done(int i) const override { return done_[i]; }
  learning::EpisodeEnd end(int i) const override { return end_[i]; }
  void ReleaseAttached() override {
    for (int r = 1; r < ranks_; ++r) SendCommand(r, kRelease, nullptr, 0, MPI_DOUBLE);
    local_->ReleaseAttached();
  }

 private:
  void CopyLocal(int i) {
    obs_[i] = local_->observation(i);
    privileged_[i] = local_->privileged(i);
    done_[i] = local_->done(i);
    end_[i] = local_->end(i);
  }

  /// The replies of ranks 1.. to a reset or step: the state of each environment that was active.
  void ReceiveStates(const std::vector<char>& active, std::vector<learning::EnvStep>* steps) {
    const int d = observation_size(), stride = kEndFields + d + learning::kPrivilegedSize;
    for (int r = 1; r < ranks_; ++r) {
      int n_active = 0;
      for (int i = begin_[r]; i < begin_[r + 1]; ++i) n_active += active[i] ? 1 : 0;
      std::vector<double> reply(static_cast<size_t>(n_active) * stride);
      MPI_Recv(reply.data(), static_cast<int>(reply.size()), MPI_DOUBLE, r, kTagReply, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      const double* p = reply.data();
      for (int i = begin_[r]; i < begin_[r + 1]; ++i) {
        if (!active[i]) continue;
        learning::EnvStep& s = (*steps)[i];
        s.reward = static_cast<float>(p[0]);
        s.terminal = p[1] != 0;
        s.truncated = p[2] != 0;
        done_[i] = p[3] != 0;
        end_[i].reason = static_cast<engine::EndReason>(static_cast<int>(p[4]));
        end_[i].touched_down = p[5] != 0;
        end_[i].success = p[6] != 0;
        end_[i].touchdown_distance = p[7];
        for (int k = 0; k < d; ++k) obs_[i][k] = static_cast<float>(p[kEndFields + k]);
        for (int k = 0; k < learning::kPrivilegedSize; ++k)
          privileged_[i][k] = static_cast<float>(p[kEndFields + d + k]);
        p += stride;
      }
    }
  }

  learning::EnvGroupSpec spec_;
  int ranks_;
  std::unique_ptr<learning::LocalEnvGroup> local_;
  std::vector<int> begin_;  // rank r's block: [begin_[r], begin_[r + 1])
  std::vector<Eigen::VectorXf> obs_, privileged_;
  std::vector<char> done_;
  std::vector<learning::EpisodeEnd> end_;
};

}  // namespace

std::unique_ptr<learning::EnvGroup> MakeMpiEnvGroup(const learning::EnvGroupSpec& spec) {
  return std::make_unique<MpiEnvGroup>(spec);
}

void ServeEnvs(const learning::EnvGroupSpec& spec) {
  if (spec.count < MpiWorld::size())
    throw std::invalid_argument("--envs (" + std::to_string(spec.count) + ") must be at least the MPI ranks (" +
                                std::to_string(MpiWorld::size()) + ")");
  learning::LocalEnvGroup envs(BlockSpec(spec, MpiWorld::rank()));
  const int m = envs.size();
  std::vector<learning::EnvStep> steps(m);
  std::vector<char> active(m);
  std::vector<int> column(m);
  for (;;) {
    int header[2];
    MPI_Recv(header, 2, MPI_INT, 0, kTagCommand, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const int count = header[1];
    if (header[0] == kStop) return;
    if (header[0] == kRelease) {
      envs.ReleaseAttached();
      continue;
    }
    std::vector<double> reply;
    if (header[0] == kReset) {
      std::vector<std::uint64_t> p(count);
      MPI_Recv(p.data(), count, MPI_UINT64_T, 0, kTagPayload, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      std::vector<learning::ResetRequest> requests(m);
      for (int i = 0; i < m; ++i)
        requests[i] = {static_cast<int>(p[4 * i]), p[4 * i + 1], p[4 * i + 2], std::bit_cast<double>(p[4 * i + 3])};
      envs.Reset(requests);
      for (int i = 0; i < m; ++i) PackState(envs, i, learning::EnvStep{}, &reply);
    } else {
      std::vector<double> p(count);
      MPI_Recv(p.data(), count, MPI_DOUBLE, 0, kTagPayload, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (header[0] == kStep) {
        Eigen::MatrixXf actions(2, m);
        for (int i = 0; i < m; ++i) {
          active[i] = p[3 * i] != 0;
          column[i] = i;
          actions(0, i) = static_cast<float>(p[3 * i + 1]);
          actions(1, i) = static_cast<float>(p[3 * i + 2]);
        }
        envs.Step(active, actions, column, &steps);
        for (int i = 0; i < m; ++i)
          if (active[i]) PackState(envs, i, steps[i], &reply);
      } else if (header[0] == kDemo) {
        for (int i = 0; i < m; ++i) active[i] = p[i] != 0;
        std::vector<Eigen::Vector2f> demo(m, Eigen::Vector2f::Zero());
        envs.DemoActions(active, &demo);
        for (int i = 0; i < m; ++i) reply.insert(reply.end(), {demo[i].x(), demo[i].y()});
      } else {
        throw std::logic_error("ServeEnvs: unknown command " + std::to_string(header[0]));
      }
    }
    MPI_Send(reply.data(), static_cast<int>(reply.size()), MPI_DOUBLE, 0, kTagReply, MPI_COMM_WORLD);
  }
}

}  // namespace alight::distributed
