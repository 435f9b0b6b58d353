// The portable random numbers: the engine's output is the C++ standard's, the draws are this
// library's own (the same on every standard library), and golden values pin them so that a change of
// algorithm, which would change every episode, cannot pass unnoticed.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "common/random.h"

using namespace alight;

TEST_CASE("Random draws from std::mt19937_64, whose 10000th word the standard fixes", "[common][random]") {
  common::Random r;  // seed 0 here; the standard's check uses the default seed 5489
  r.engine().seed(5489u);
  r.engine().discard(9999);
  const std::uint64_t w = r.engine()();
  CHECK(w == 9981545732273789042ull);  // [rand.predef]: mt19937_64's 10000th invocation
  common::Random u;
  u.engine().seed(5489u);
  u.engine().discard(9999);
  CHECK(u.Uniform() == static_cast<double>(w >> 11) * 0x1.0p-53);  // the top 53 bits
}

TEST_CASE("the draws of a seed are pinned (they are every episode's noise)", "[common][random]") {
  common::Random r(42);
  CHECK(r.Uniform() == 0x1.82a3befaddcbcp-1);
  CHECK(r.Normal() == 0x1.6f501e1f0411cp-1);
  CHECK(r.Normal() == 0x1.4d139a2d63185p+0);  // the polar method's second of the pair
  common::BasicRandom<common::Xoshiro256ss> x(7);
  CHECK(x.Bits() == 16364480853149029173ull);
  CHECK(x.Normal() == 0x1.3b3def6050234p-1);
}

TEST_CASE("uniform and normal draws have the moments they should", "[common][random]") {
  common::Random r(3);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform();
    su += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    const double z = r.Normal(1.0, 2.0);
    sn += z;
    sn2 += (z - 1.0) * (z - 1.0);
  }
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  CHECK(su / n == Approx(0.5).margin(0.005));  // std of the mean: 0.29 / sqrt(n) = 0.0006
  CHECK(sn / n == Approx(1.0).margin(0.02));   // 2 / sqrt(n) = 0.0045
  CHECK(std::sqrt(sn2 / n) == Approx(2.0).margin(0.02));
}
