// The laser rangefinder: a ray cast to whatever is below.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/world.h"

using namespace alight;

namespace {
std::shared_ptr<const vehicles::MulticopterModel> PaperQuad() {
  return std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(vehicles::MulticopterParams{}));
}
}  // namespace

TEST_CASE("the rangefinder reads the height over the ground and over a box", "[engine]") {
  engine::World world;
  world.AddStaticBox({5, 0, 1.0}, {1.0, 1.0, 1.0});  // top at z = 2 m
  engine::UavInitialState over_ground, over_box;
  over_ground.p_W = {0, 0, 10};
  over_box.p_W = {5.5, 0.5, 10};
  world.AddUav(PaperQuad(), over_ground);
  world.AddUav(PaperQuad(), over_box);
  engine::RangefinderParams p;
  const auto a = world.Range(0, p, nullptr);
  const auto b = world.Range(1, p, nullptr);
  REQUIRE(a.valid);
  REQUIRE(b.valid);
  CHECK(a.range == Approx(10.0).margin(1e-6));
  CHECK(b.range == Approx(8.0).margin(1e-6));
}

TEST_CASE("the rangefinder has no return beyond its range and ignores its own UAV", "[engine]") {
  engine::World world;
  engine::UavInitialState init;
  init.p_W = {0, 0, 10};
  world.AddUav(PaperQuad(), init);
  engine::RangefinderParams p;
  p.max_range = 5.0;
  const auto r = world.Range(0, p, nullptr);
  CHECK_FALSE(r.valid);
  CHECK(std::isnan(r.range));
  // A second UAV right below is "whatever is below".
  engine::UavInitialState below;
  below.p_W = {0, 0, 7};
  world.AddUav(PaperQuad(), below);
  const auto r2 = world.Range(0, p, nullptr);
  REQUIRE(r2.valid);
  CHECK(r2.range == Approx(3.0 - 0.03).margin(1e-6));  // to the top of its box
}

TEST_CASE("rangefinder noise has the configured spread and is reproducible", "[engine]") {
  engine::World world;
  world.AddUav(PaperQuad(), {});
  engine::RangefinderParams p;
  p.noise_std = 0.05;
  common::Random rng(42), again(42);
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double e = world.Range(0, p, &rng).range - 10.0;
    CHECK(world.Range(0, p, &again).range - 10.0 == e);
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::abs(mean) < 4 * 0.05 / std::sqrt(n));
  CHECK(sd == Approx(0.05).epsilon(0.06));
}
