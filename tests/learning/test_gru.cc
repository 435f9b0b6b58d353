// The GRU against central finite differences (parameters, inputs, initial state), its step against
// its sequence pass, and back-propagation through time learning a task that needs memory.
#include <catch2/catch.hpp>

#include <cmath>

#include "learning/gru.h"
#include "learning/mlp.h"

using namespace alight::learning;

namespace {

Eigen::MatrixXf Random(int r, int c, Rng* rng, double scale = 1.0) {
  Eigen::MatrixXf m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = static_cast<float>(rng->Uniform(-scale, scale));
  return m;
}

// Scalar loss L = sum(w .* hs) over the whole sequence, so dL/dhs = w.
double Loss(Gru& gru, const Eigen::MatrixXf& x, int steps, const Eigen::MatrixXf& h0, const Eigen::MatrixXf& w) {
  Eigen::MatrixXf hs;
  gru.Forward(x, steps, h0, &hs);
  return (hs.cast<double>().array() * w.cast<double>().array()).sum();
}

}  // namespace

TEST_CASE("GRU gradients through time match central finite differences", "[learning][gru]") {
  Rng rng(11);
  const int inputs = 4, hidden = 5, steps = 6, batch = 3;
  Gru gru(inputs, hidden);
  gru.Init(&rng);
  REQUIRE(gru.param_count() == 3 * hidden * (inputs + hidden + 2));
  const Eigen::MatrixXf x = Random(inputs, steps * batch, &rng), h0 = Random(hidden, batch, &rng, 0.5);
  const Eigen::MatrixXf w = Random(hidden, steps * batch, &rng);
  Eigen::MatrixXf hs, dx, dh0;
  gru.Forward(x, steps, h0, &hs);
  std::vector<float> grad(gru.param_count());
  gru.Backward(w, grad.data(), &dx, &dh0);
  // A float cell in double sums: a step of 1e-3 keeps the error ~1e-4 (as the MLP's check).
  const float h = 1e-3f;
  auto fd_of = [&](float* v) {
    const float keep = *v;
    *v = keep + h;
    const double up = Loss(gru, x, steps, h0, w);
    *v = keep - h;
    const double down = Loss(gru, x, steps, h0, w);
    *v = keep;
    return (up - down) / (2.0 * h);
  };
  auto rel = [](double fd, double analytic) { return std::abs(fd - analytic) / std::max(1.0, std::abs(fd)); };
  double worst = 0.0;
  for (int k = 0; k < gru.param_count(); ++k) worst = std::max(worst, rel(fd_of(gru.params() + k), grad[k]));
  CHECK(worst < 2e-3);
  double worst_x = 0.0, worst_h0 = 0.0;
  for (int i = 0; i < inputs; ++i)
    for (int j = 0; j < steps * batch; ++j) {
      Eigen::MatrixXf xp = x, xm = x;
      xp(i, j) += h;
      xm(i, j) -= h;
      const double fd = (Loss(gru, xp, steps, h0, w) - Loss(gru, xm, steps, h0, w)) / (2.0 * h);
      worst_x = std::max(worst_x, rel(fd, dx(i, j)));
    }
  for (int i = 0; i < hidden; ++i)
    for (int j = 0; j < batch; ++j) {
      Eigen::MatrixXf hp = h0, hm = h0;
      hp(i, j) += h;
      hm(i, j) -= h;
      const double fd = (Loss(gru, x, steps, hp, w) - Loss(gru, x, steps, hm, w)) / (2.0 * h);
      worst_h0 = std::max(worst_h0, rel(fd, dh0(i, j)));
    }
  CHECK(worst_x < 2e-3);
  CHECK(worst_h0 < 2e-3);
  // The gradient is not trivially small: the check has something to compare.
  double norm = 0.0;
  for (float g : grad) norm += g * g;
  CHECK(std::sqrt(norm) > 0.1);
}

TEST_CASE("GRU: the step matches the sequence pass, and the weights round-trip", "[learning][gru]") {
  Rng rng(3);
  Gru gru(3, 4);
  gru.Init(&rng);
  const int steps = 5, batch = 2;
  const Eigen::MatrixXf x = Random(3, steps * batch, &rng), h0 = Random(4, batch, &rng);
  Eigen::MatrixXf hs;
  gru.Forward(x, steps, h0, &hs);
  Eigen::MatrixXf h = h0, next;
  for (int t = 0; t < steps; ++t) {
    gru.Predict(x.middleCols(t * batch, batch), h, &next);
    h = next;
    CHECK((h - hs.middleCols(t * batch, batch)).cwiseAbs().maxCoeff() < 1e-6f);
  }
  Gru copy(3, 4);
  copy.SetWeights(gru.Weights());
  Eigen::MatrixXf hs2;
  copy.Forward(x, steps, h0, &hs2);
  CHECK(hs2 == hs);
  CHECK_THROWS_AS(Gru(3, 5).SetWeights(gru.Weights()), std::invalid_argument);
  CHECK_THROWS_AS(gru.Forward(x, steps + 1, h0, &hs), std::invalid_argument);
}

TEST_CASE("GRU: back-propagation through time learns to recall an input from three steps back", "[learning][gru]") {
  // y_t = x_(t-3): a memoryless map cannot do better than predicting 0 (loss 1/6 for U(-1, 1) inputs).
  Rng rng(5);
  const int steps = 12, batch = 32, delay = 3, hidden = 16;
  Gru gru(1, hidden);
  gru.Init(&rng);
  Mlp head(hidden, {{1, Activation::kLinear}});
  head.Init(&rng, 0.1f);
  Adam gru_opt(gru.param_count(), {3e-3f}), head_opt(head.param_count(), {3e-3f});
  std::vector<float> g_gru(gru.param_count()), g_head(head.param_count());
  const Eigen::MatrixXf h0 = Eigen::MatrixXf::Zero(hidden, batch);
  double loss = 1.0;
  for (int it = 0; it < 1500; ++it) {
    const Eigen::MatrixXf x = Random(1, steps * batch, &rng);
    Eigen::MatrixXf hs;
    gru.Forward(x, steps, h0, &hs);
    const Eigen::MatrixXf& y = head.Forward(hs);
    Eigen::MatrixXf dy = Eigen::MatrixXf::Zero(1, steps * batch);
    double sum = 0.0;
    int count = 0;
    for (int t = delay; t < steps; ++t)
      for (int j = 0; j < batch; ++j) {
        const int c = t * batch + j;
        const float e = y(0, c) - x(0, (t - delay) * batch + j);
        sum += 0.5 * e * e;
        dy(0, c) = e;
        ++count;
      }
    dy /= static_cast<float>(count);
    const Eigen::MatrixXf dh = head.Backward(dy, g_head.data());
    gru.Backward(dh, g_gru.data());
    gru_opt.Step(gru.params(), g_gru.data());
    head_opt.Step(head.params(), g_head.data());
    loss = sum / count;
  }
  CHECK(loss < 0.02);  // a twelfth of the memoryless bound 1/6
}
