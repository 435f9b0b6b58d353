// The learner's random numbers: common's portable draws over xoshiro256** (same numbers on every
// platform and standard library), with its full state for checkpoints, so training runs are
// bit-identical for a seed and `--resume` continues them exactly.
#pragma once

#include <cstdint>

#include "common/random.h"

namespace alight::learning {

class Rng : public common::BasicRandom<common::Xoshiro256ss> {
 public:
  explicit Rng(std::uint64_t seed = 0) : BasicRandom(seed) {}
  void Seed(std::uint64_t seed) {
    engine().Seed(seed);
    set_spare(false, 0.0);
  }

  /// The full state, for checkpoints (its layout is the checkpoint format's).
  struct State {
    std::uint64_t s[4];
    bool has_spare;
    double spare;
  };
  State state() const {
    const std::uint64_t* s = engine().state();
    return {{s[0], s[1], s[2], s[3]}, has_spare(), spare()};
  }
  void set_state(const State& st) {
    for (int i = 0; i < 4; ++i) engine().state()[i] = st.s[i];
    set_spare(st.has_spare, st.spare);
  }
};

}  // namespace alight::learning
