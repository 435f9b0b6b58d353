// MLP forward/backward against finite differences, Adam's step, the critic's action gradient.
#include <catch2/catch.hpp>

#include <cmath>

#include "learning/agent.h"
#include "learning/mlp.h"
#include "learning/policy_input.h"
#include "learning/train_config.h"
#include "tests/common/enum_round_trip.h"

using namespace alight::learning;

namespace {

// Scalar loss L = sum(w_out .* y) for a fixed random w_out, so dL/dy = w_out.
double Loss(Mlp& net, const Eigen::MatrixXf& x, const Eigen::MatrixXf& w_out) {
  Eigen::MatrixXf y;
  net.Predict(x, &y);
  return (y.cast<double>().array() * w_out.cast<double>().array()).sum();
}

Eigen::MatrixXf Random(int r, int c, Rng* rng, double scale = 1.0) {
  Eigen::MatrixXf m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = static_cast<float>(rng->Uniform(-scale, scale));
  return m;
}

}  // namespace

TEST_CASE("MLP gradients match central finite differences", "[learning][mlp]") {
  Rng rng(7);
  for (Activation out : {Activation::kTanh, Activation::kLinear}) {
    Mlp net(5, {{7, Activation::kRelu}, {6, Activation::kTanh}, {3, out}});
    net.Init(&rng, 0.5f);
    const Eigen::MatrixXf x = Random(5, 4, &rng), w_out = Random(3, 4, &rng);
    net.Forward(x);
    std::vector<float> grad(net.param_count());
    const Eigen::MatrixXf dx = net.Backward(w_out, grad.data());
    // Parameters (in double through a float network: a step of 1e-3 keeps the error ~1e-4).
    const float h = 1e-3f;
    double worst = 0.0;
    for (int k = 0; k < net.param_count(); ++k) {
      const float keep = net.params()[k];
      net.params()[k] = keep + h;
      const double up = Loss(net, x, w_out);
      net.params()[k] = keep - h;
      const double down = Loss(net, x, w_out);
      net.params()[k] = keep;
      const double fd = (up - down) / (2.0 * h);
      worst = std::max(worst, std::abs(fd - grad[k]) / std::max(1.0, std::abs(fd)));
    }
    CHECK(worst < 2e-3);
    // Inputs.
    double worst_x = 0.0;
    for (int i = 0; i < x.rows(); ++i)
      for (int j = 0; j < x.cols(); ++j) {
        Eigen::MatrixXf xp = x, xm = x;
        xp(i, j) += h;
        xm(i, j) -= h;
        const double fd = (Loss(net, xp, w_out) - Loss(net, xm, w_out)) / (2.0 * h);
        worst_x = std::max(worst_x, std::abs(fd - dx(i, j)) / std::max(1.0, std::abs(fd)));
      }
    CHECK(worst_x < 2e-3);
  }
}

TEST_CASE("Forward and Predict agree - layers round-trip", "[learning][mlp]") {
  Rng rng(3);
  Mlp net(4, {{8, Activation::kRelu}, {2, Activation::kTanh}});
  net.Init(&rng);
  const Eigen::MatrixXf x = Random(4, 5, &rng);
  Eigen::MatrixXf y;
  net.Predict(x, &y);
  CHECK((net.Forward(x) - y).norm() == 0.0f);
  Mlp copy(4, {{8, Activation::kRelu}, {2, Activation::kTanh}});
  copy.SetLayers(net.Layers());
  Eigen::MatrixXf y2;
  copy.Predict(x, &y2);
  CHECK((y2 - y).norm() == 0.0f);
  Mlp other(4, {{9, Activation::kRelu}, {2, Activation::kTanh}});
  CHECK_THROWS(other.SetLayers(net.Layers()));
}

TEST_CASE("Adam's first step is -lr * sign(grad) and it minimises a quadratic", "[learning][mlp]") {
  Adam adam(3, AdamConfig{0.1f, 0.9f, 0.999f, 1e-8f});
  float p[3] = {1.0f, -2.0f, 0.5f};
  const float g[3] = {4.0f, -0.001f, 0.0f};
  adam.Step(p, g);
  CHECK(p[0] == Approx(0.9f).margin(1e-6));
  CHECK(p[1] == Approx(-1.9f).margin(1e-4));
  CHECK(p[2] == 0.5f);
  // f = sum (p - 3)^2
  Adam a2(3, AdamConfig{0.05f, 0.9f, 0.999f, 1e-8f});
  float q[3] = {0.0f, 10.0f, -4.0f};
  for (int i = 0; i < 2000; ++i) {
    float gq[3];
    for (int k = 0; k < 3; ++k) gq[k] = 2.0f * (q[k] - 3.0f);
    a2.Step(q, gq);
  }
  for (float v : q) CHECK(v == Approx(3.0f).margin(1e-2));
}

TEST_CASE("The critic's dQ/da matches finite differences, joint and the paper's split layer", "[learning][mlp]") {
  for (int split : {0, 5}) {
    TrainConfig c;
    c.critic_hidden = {12, 8};
    c.critic_split_state = split;
    Critic critic(4, 2, c);
    Rng rng(11);
    critic.Init(&rng);
    // Larger last-layer weights, so the gradient is not tiny.
    for (auto& n : critic.nets())
      for (int k = 0; k < n.param_count(); ++k) n.params()[k] = static_cast<float>(rng.Uniform(-0.6, 0.6));
    const Eigen::MatrixXf s = Random(4, 3, &rng), a = Random(2, 3, &rng);
    critic.Forward(s, a);
    const Eigen::MatrixXf ones = Eigen::MatrixXf::Ones(1, 3);
    const Eigen::MatrixXf da = critic.Backward(ones, true);
    const float h = 1e-3f;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) {
        Eigen::MatrixXf ap = a, am = a;
        ap(i, j) += h;
        am(i, j) -= h;
        const double fd = (critic.Forward(s, ap).sum() - critic.Forward(s, am).sum()) / (2.0 * h);
        CHECK(da(i, j) == Approx(fd).margin(2e-3));
      }
    // A parameter gradient of the head, too.
    critic.Forward(s, a);
    critic.Backward(ones, true);
    Mlp& head = critic.nets().back();
    const float g0 = critic.grads().back()[0];
    const float keep = head.params()[0];
    head.params()[0] = keep + h;
    const double up = critic.Forward(s, a).sum();
    head.params()[0] = keep - h;
    const double down = critic.Forward(s, a).sum();
    head.params()[0] = keep;
    CHECK(g0 == Approx((up - down) / (2.0 * h)).margin(2e-3));
  }
}

TEST_CASE("learning's enum names parse back, and the old names and messages hold", "[learning][enum_names]") {
  using namespace alight::learning;
  alight::testing::CheckRoundTrip(kActivationNames);
  alight::testing::CheckRoundTrip(kObservationKindNames);
  alight::testing::CheckRoundTrip(kBasePilotNames);
  alight::testing::CheckRoundTrip(kAlgoNames);
  alight::testing::CheckRoundTrip(kExplorationNames);
  CHECK(ActivationFromName("tanh") == Activation::kTanh);
  CHECK_THROWS_WITH(ActivationFromName("gelu"), "unknown activation 'gelu' (known: linear, relu, tanh)");
  CHECK(ObservationKindName(ObservationKind::kEstimated) == "estimated");
  CHECK_THROWS_WITH(ObservationKindFromName("pixels"),
                    "observation (pixels) must be scenario, paper, extended, estimated or history");
  CHECK_THROWS_WITH(BasePilotFromName("lqr"), "base_pilot (lqr) must be none or pid");
  CHECK(AlgoName(Algo::kTd3) == "td3");
}
