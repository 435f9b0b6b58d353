// A gated recurrent unit (Cho et al. 2014) on Eigen (float), batched over columns, with its own
// forward pass over a sequence and back-propagation through time: the memory of a recurrent actor
// (docs/training.md, `actor_memory`). The cell, in the convention of PyTorch's nn.GRU and ONNX's GRU
// with linear_before_reset:
//   r  = sigmoid(W_ir x + b_ir + W_hr h + b_hr)
//   z  = sigmoid(W_iz x + b_iz + W_hz h + b_hz)
//   n  = tanh(W_in x + b_in + r .* (W_hn h + b_hn))
//   h' = (1 - z) .* n + z .* h
// Parameters live in one contiguous vector: W_i (3H x I, gates r, z, n stacked), W_h (3H x H), b_i (3H),
// b_h (3H), column-major.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "learning/rng.h"

namespace alight::learning {

/// The GRU's parameters as plain matrices (file formats).
struct GruWeights {
  Eigen::MatrixXf w_input;   ///< 3H x I
  Eigen::MatrixXf w_hidden;  ///< 3H x H
  Eigen::VectorXf b_input;   ///< 3H
  Eigen::VectorXf b_hidden;  ///< 3H
};

class Gru {
 public:
  Gru() = default;
  Gru(int inputs, int hidden);

  int inputs() const { return inputs_; }
  int hidden() const { return hidden_; }
  int param_count() const { return static_cast<int>(params_.size()); }
  bool empty() const { return hidden_ == 0; }

  /// Every parameter U(+-1/sqrt(H)) (PyTorch's default).
  void Init(Rng* rng);

  /// One step for a batch (columns) that keeps nothing (acting): h_next = cell(x, h).
  void Predict(const Eigen::Ref<const Eigen::MatrixXf>& x, const Eigen::Ref<const Eigen::MatrixXf>& h,
               Eigen::MatrixXf* h_next) const;

  /// A sequence of `steps` steps of a batch of n columns: x is I x (steps * n), step t in columns
  /// [t n, (t + 1) n); h0 is H x n. Writes the hidden state after each step into hs (H x steps n, laid
  /// out as x) and keeps what Backward needs.
  void Forward(const Eigen::Ref<const Eigen::MatrixXf>& x, int steps, const Eigen::Ref<const Eigen::MatrixXf>& h0,
               Eigen::MatrixXf* hs);
  /// Back-propagates dL/dhs (H x steps n, laid out as the last Forward's hs) through time: writes
  /// dL/dparams into `grad` (param_count floats, overwritten) and, when not null, dL/dx (I x steps n)
  /// and dL/dh0 (H x n).
  void Backward(const Eigen::Ref<const Eigen::MatrixXf>& dhs, float* grad, Eigen::MatrixXf* dx = nullptr,
                Eigen::MatrixXf* dh0 = nullptr);

  float* params() { return params_.data(); }
  const float* params() const { return params_.data(); }
  GruWeights Weights() const;
  /// Sets the parameters from weights of this cell's shape; throws std::invalid_argument otherwise.
  void SetWeights(const GruWeights& w);

 private:
  using MapM = Eigen::Map<Eigen::MatrixXf>;
  using MapV = Eigen::Map<Eigen::VectorXf>;
  using CMapM = Eigen::Map<const Eigen::MatrixXf>;
  using CMapV = Eigen::Map<const Eigen::VectorXf>;
  CMapM Wi() const { return CMapM(params_.data(), 3 * hidden_, inputs_); }
  CMapM Wh() const { return CMapM(params_.data() + wh_, 3 * hidden_, hidden_); }
  CMapV Bi() const { return CMapV(params_.data() + bi_, 3 * hidden_); }
  CMapV Bh() const { return CMapV(params_.data() + bh_, 3 * hidden_); }

  int inputs_ = 0, hidden_ = 0;
  size_t wh_ = 0, bi_ = 0, bh_ = 0;  // offsets into params_
  std::vector<float> params_;
  // The last Forward: its inputs, the state before each step, the gates and W_hn h + b_hn.
  int steps_ = 0, batch_ = 0;
  Eigen::MatrixXf x_, h_prev_, r_, z_, n_, ghn_;
};

}  // namespace alight::learning
