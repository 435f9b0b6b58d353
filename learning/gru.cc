// The GRU's step, its sequence forward pass and back-propagation through time.
#include "learning/gru.h"

#include <cmath>
#include <stdexcept>

namespace alight::learning {

namespace {

Eigen::MatrixXf Sigmoid(const Eigen::MatrixXf& a) { return (1.0f + (-a.array()).exp()).inverse().matrix(); }

}  // namespace

Gru::Gru(int inputs, int hidden) : inputs_(inputs), hidden_(hidden) {
  if (inputs <= 0 || hidden <= 0) throw std::invalid_argument("a GRU needs at least one input and one unit");
  const size_t g = 3 * static_cast<size_t>(hidden);
  wh_ = g * static_cast<size_t>(inputs);
  bi_ = wh_ + g * static_cast<size_t>(hidden);
  bh_ = bi_ + g;
  params_.assign(bh_ + g, 0.0f);
}

void Gru::Init(Rng* rng) {
  const double r = 1.0 / std::sqrt(static_cast<double>(hidden_));
  for (float& p : params_) p = static_cast<float>(rng->Uniform(-r, r));
}

void Gru::Predict(const Eigen::Ref<const Eigen::MatrixXf>& x, const Eigen::Ref<const Eigen::MatrixXf>& h,
                  Eigen::MatrixXf* h_next) const {
  if (x.rows() != inputs_ || h.rows() != hidden_ || x.cols() != h.cols())
    throw std::invalid_argument("GRU step inputs have the wrong shape");
  const int H = hidden_;
  Eigen::MatrixXf gi = Wi() * x;
  gi.colwise() += Bi();
  Eigen::MatrixXf gh = Wh() * h;
  gh.colwise() += Bh();
  const Eigen::MatrixXf r = Sigmoid(gi.topRows(H) + gh.topRows(H));
  const Eigen::MatrixXf z = Sigmoid(gi.middleRows(H, H) + gh.middleRows(H, H));
  const Eigen::MatrixXf n = (gi.bottomRows(H).array() + r.array() * gh.bottomRows(H).array()).tanh().matrix();
  *h_next = ((1.0f - z.array()) * n.array() + z.array() * h.array()).matrix();
}

void Gru::Forward(const Eigen::Ref<const Eigen::MatrixXf>& x, int steps, const Eigen::Ref<const Eigen::MatrixXf>& h0,
                  Eigen::MatrixXf* hs) {
  const int n = static_cast<int>(h0.cols());
  if (steps <= 0 || x.rows() != inputs_ || h0.rows() != hidden_ || x.cols() != static_cast<Eigen::Index>(steps) * n)
    throw std::invalid_argument("GRU sequence inputs have the wrong shape");
  const int H = hidden_;
  steps_ = steps;
  batch_ = n;
  x_ = x;
  // Every step's input part at once: one product over the whole sequence.
  Eigen::MatrixXf gi = Wi() * x_;
  gi.colwise() += Bi();
  const Eigen::Index cols = x.cols();
  h_prev_.resize(H, cols);
  r_.resize(H, cols);
  z_.resize(H, cols);
  n_.resize(H, cols);
  ghn_.resize(H, cols);
  hs->resize(H, cols);
  Eigen::MatrixXf h = h0, gh;
  for (int t = 0; t < steps; ++t) {
    const Eigen::Index c = static_cast<Eigen::Index>(t) * n;
    h_prev_.middleCols(c, n) = h;
    gh = Wh() * h;
    gh.colwise() += Bh();
    auto gi_t = gi.middleCols(c, n);
    r_.middleCols(c, n) = Sigmoid(gi_t.topRows(H) + gh.topRows(H));
    z_.middleCols(c, n) = Sigmoid(gi_t.middleRows(H, H) + gh.middleRows(H, H));
    ghn_.middleCols(c, n) = gh.bottomRows(H);
    n_.middleCols(c, n) =
        (gi_t.bottomRows(H).array() + r_.middleCols(c, n).array() * gh.bottomRows(H).array()).tanh().matrix();
    h = ((1.0f - z_.middleCols(c, n).array()) * n_.middleCols(c, n).array() + z_.middleCols(c, n).array() * h.array())
            .matrix();
    hs->middleCols(c, n) = h;
  }
}

void Gru::Backward(const Eigen::Ref<const Eigen::MatrixXf>& dhs, float* grad, Eigen::MatrixXf* dx,
                   Eigen::MatrixXf* dh0) {
  const int H = hidden_, n = batch_;
  if (dhs.rows() != H || dhs.cols() != x_.cols()) throw std::invalid_argument("GRU dL/dh has the wrong shape");
  // dL/d(pre-activations) of the input part (dgi) and of the hidden part (dgh), every step.
  Eigen::MatrixXf dgi(3 * H, x_.cols()), dgh(3 * H, x_.cols());
  Eigen::MatrixXf carry = Eigen::MatrixXf::Zero(H, n);
  for (int t = steps_ - 1; t >= 0; --t) {
    const Eigen::Index c = static_cast<Eigen::Index>(t) * n;
    const Eigen::ArrayXXf dh = (dhs.middleCols(c, n) + carry).array();
    const Eigen::ArrayXXf r = r_.middleCols(c, n).array(), z = z_.middleCols(c, n).array(),
                          nn = n_.middleCols(c, n).array(), hp = h_prev_.middleCols(c, n).array();
    const Eigen::ArrayXXf da_n = dh * (1.0f - z) * (1.0f - nn.square());
    const Eigen::ArrayXXf da_z = dh * (hp - nn) * z * (1.0f - z);
    const Eigen::ArrayXXf da_r = da_n * ghn_.middleCols(c, n).array() * r * (1.0f - r);
    auto gi = dgi.middleCols(c, n);
    auto gh = dgh.middleCols(c, n);
    gi.topRows(H) = da_r.matrix();
    gi.middleRows(H, H) = da_z.matrix();
    gi.bottomRows(H) = da_n.matrix();
    gh.topRows(H) = da_r.matrix();
    gh.middleRows(H, H) = da_z.matrix();
    gh.bottomRows(H) = (da_n * r).matrix();
    carry = (dh * z).matrix() + Wh().transpose() * gh;
  }
  MapM(grad, 3 * H, inputs_).noalias() = dgi * x_.transpose();
  MapM(grad + wh_, 3 * H, H).noalias() = dgh * h_prev_.transpose();
  MapV(grad + bi_, 3 * H) = dgi.rowwise().sum();
  MapV(grad + bh_, 3 * H) = dgh.rowwise().sum();
  if (dx) *dx = Wi().transpose() * dgi;
  if (dh0) *dh0 = carry;
}

GruWeights Gru::Weights() const { return {Wi(), Wh(), Bi(), Bh()}; }

void Gru::SetWeights(const GruWeights& w) {
  const int g = 3 * hidden_;
  if (w.w_input.rows() != g || w.w_input.cols() != inputs_ || w.w_hidden.rows() != g || w.w_hidden.cols() != hidden_ ||
      w.b_input.size() != g || w.b_hidden.size() != g)
    throw std::invalid_argument("GRU weights have the wrong shape");
  MapM(params_.data(), g, inputs_) = w.w_input;
  MapM(params_.data() + wh_, g, hidden_) = w.w_hidden;
  MapV(params_.data() + bi_, g) = w.b_input;
  MapV(params_.data() + bh_, g) = w.b_hidden;
}

}  // namespace alight::learning
