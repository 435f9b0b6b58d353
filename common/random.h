// Portable random numbers: uniform and normal draws written out here (not std::'s distributions, whose
// algorithms differ between standard libraries), over engines whose output the standard or the
// algorithm's paper fixes. The same seed gives the same numbers with any compiler and library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "common/seeds.h"

namespace alight::common {

/// xoshiro256** (Blackman and Vigna, 2018), seeded through SplitMix64: small, fast, and its state can
/// be saved (the learner's checkpoints).
class Xoshiro256ss {
 public:
  using result_type = std::uint64_t;
  explicit Xoshiro256ss(std::uint64_t seed = 0) { Seed(seed); }
  void Seed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& s : s_) s = x = Mix64(x);
  }
  std::uint64_t operator()() {
    const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  std::uint64_t* state() { return s_; }
  const std::uint64_t* state() const { return s_; }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

/// Uniform and normal draws over a 64-bit engine (`Engine()` returns uniformly distributed 64-bit
/// words). Every stream of an episode and of the learner is one of these.
template <class Engine>
class BasicRandom {
 public:
  explicit BasicRandom(std::uint64_t seed = 0) : engine_(seed) {}

  /// 64 random bits.
  std::uint64_t Bits() { return engine_(); }
  /// Uniform in [0, 1): the top 53 bits of one word.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n).
  std::uint64_t Below(std::uint64_t n) { return static_cast<std::uint64_t>(Uniform() * static_cast<double>(n)); }
  /// Standard normal, Marsaglia's polar method on Uniform(): pairs, the second kept for the next call.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double x, y, r;
    do {
      x = 2.0 * Uniform() - 1.0;
      y = 2.0 * Uniform() - 1.0;
      r = x * x + y * y;
    } while (r >= 1.0 || r == 0.0);
    const double m = std::sqrt(-2.0 * std::log(r) / r);
    spare_ = y * m;
    has_spare_ = true;
    return x * m;
  }
  /// Normal with mean `mean` and standard deviation `std`.
  double Normal(double mean, double std) { return mean + std * Normal(); }

  Engine& engine() { return engine_; }
  const Engine& engine() const { return engine_; }
  bool has_spare() const { return has_spare_; }
  double spare() const { return spare_; }
  /// Restores the kept second normal (with the engine's state: a checkpoint).
  void set_spare(bool has_spare, double spare) {
    has_spare_ = has_spare;
    spare_ = spare;
  }

 private:
  Engine engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// The simulation's streams: std::mt19937_64, whose output the C++ standard specifies.
using Random = BasicRandom<std::mt19937_64>;

}  // namespace alight::common
