// Small multilayer perceptrons on Eigen (float) with their own batched forward and backward pass,
// and Adam. Parameters live in one contiguous vector (easy to average, save and optimise).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/enum_names.h"
#include "learning/rng.h"

namespace alight::learning {

enum class Activation { kLinear, kRelu, kTanh };
inline constexpr auto kActivationNames = std::to_array<common::EnumName<Activation>>(
    {{Activation::kLinear, "linear"}, {Activation::kRelu, "relu"}, {Activation::kTanh, "tanh"}});
std::string ActivationName(Activation a);                ///< by kActivationNames
Activation ActivationFromName(const std::string& name);  ///< throws std::invalid_argument

/// One dense layer y = act(W x + b), as exported (ONNX) or saved.
struct DenseLayer {
  Eigen::MatrixXf w;  ///< out x in
  Eigen::VectorXf b;  ///< out
  Activation act = Activation::kLinear;
};

struct LayerShape {
  int width = 0;
  Activation act = Activation::kRelu;
};

/// A feed-forward network of dense layers. Batches are columns: x is inputs x n.
class Mlp {
 public:
  Mlp() = default;
  Mlp(int inputs, std::vector<LayerShape> layers);

  int inputs() const { return inputs_; }
  int outputs() const { return layers_.empty() ? inputs_ : layers_.back().out; }
  int param_count() const { return static_cast<int>(params_.size()); }
  const std::vector<LayerShape>& shape() const { return shape_; }

  /// DDPG's initialisation (Lillicrap et al.): hidden layers U(+-1/sqrt(fan_in)), the last layer
  /// U(+-final_range) for weights and biases.
  void Init(Rng* rng, float final_range = 3e-3f);

  /// Forward pass of a batch; keeps the activations that Backward needs. Returns outputs x n.
  const Eigen::MatrixXf& Forward(const Eigen::Ref<const Eigen::MatrixXf>& x);
  /// Forward pass that keeps nothing (for acting): writes outputs x n into `y`.
  void Predict(const Eigen::Ref<const Eigen::MatrixXf>& x, Eigen::MatrixXf* y) const;
  /// Back-propagates dL/dy (outputs x n) through the last Forward: writes dL/dparams into `grad`
  /// (param_count floats, overwritten; nullptr skips them) and returns dL/dx (inputs x n).
  const Eigen::MatrixXf& Backward(const Eigen::Ref<const Eigen::MatrixXf>& dy, float* grad);

  float* params() { return params_.data(); }
  const float* params() const { return params_.data(); }
  /// this <- tau * other + (1 - tau) * this (target networks); shapes must match.
  void SoftUpdate(const Mlp& other, float tau);
  /// The layers as plain matrices (export and file formats).
  std::vector<DenseLayer> Layers() const;
  /// Sets the parameters from layers of this network's shape; throws std::invalid_argument otherwise.
  void SetLayers(const std::vector<DenseLayer>& layers);

 private:
  struct Layer {
    int in = 0, out = 0;
    Activation act = Activation::kLinear;
    size_t w = 0, b = 0;  // offsets into params_
  };
  int inputs_ = 0;
  std::vector<LayerShape> shape_;
  std::vector<Layer> layers_;
  std::vector<float> params_;
  std::vector<Eigen::MatrixXf> acts_;  // acts_[0]: input, acts_[i + 1]: output of layer i
  Eigen::MatrixXf delta_, dx_;
};

struct AdamConfig {
  float lr = 1e-3f;  ///< alpha
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-8f;
};

/// Adam (Kingma and Ba) over a flat parameter vector.
class Adam {
 public:
  Adam() = default;
  Adam(int n, AdamConfig config);
  /// One step: params -= lr * m_hat / (sqrt(v_hat) + eps).
  void Step(float* params, const float* grad);
  int n() const { return static_cast<int>(m_.size()); }
  // State (checkpoints).
  std::vector<float>& m() { return m_; }
  std::vector<float>& v() { return v_; }
  long long& t() { return t_; }
  const AdamConfig& config() const { return config_; }
  /// Changes the step size from the next step on (schedules).
  void set_lr(float lr) { config_.lr = lr; }

 private:
  AdamConfig config_;
  std::vector<float> m_, v_;
  long long t_ = 0;
};

/// The agents' ForEachState pieces: a network's parameters as f(float*, size_t); an optimiser's
/// moments as f and its step count as g(long long&).
template <typename F>
void VisitState(Mlp& m, F&& f) {
  f(m.params(), static_cast<size_t>(m.param_count()));
}
template <typename F, typename G>
void VisitState(Adam& o, F&& f, G&& g) {
  f(o.m().data(), o.m().size());
  f(o.v().data(), o.v().size());
  g(o.t());
}

}  // namespace alight::learning
