// The MLP's forward/backward passes and Adam.
#include "learning/mlp.h"

#include <cmath>
#include <stdexcept>

namespace alight::learning {

std::string ActivationName(Activation a) { return std::string(common::NameOf(kActivationNames, a)); }

Activation ActivationFromName(const std::string& name) {
  if (const auto a = common::FromName(kActivationNames, name)) return *a;
  throw std::invalid_argument("unknown activation '" + name + "' (known: " + common::ListedNames(kActivationNames) +
                              ")");
}

Mlp::Mlp(int inputs, std::vector<LayerShape> layers) : inputs_(inputs), shape_(std::move(layers)) {
  if (inputs <= 0) throw std::invalid_argument("an MLP needs at least one input");
  size_t offset = 0;
  int in = inputs;
  for (const auto& s : shape_) {
    if (s.width <= 0) throw std::invalid_argument("an MLP layer needs at least one unit");
    Layer l;
    l.in = in;
    l.out = s.width;
    l.act = s.act;
    l.w = offset;
    offset += static_cast<size_t>(l.in) * l.out;
    l.b = offset;
    offset += l.out;
    layers_.push_back(l);
    in = s.width;
  }
  params_.assign(offset, 0.0f);
  acts_.resize(layers_.size() + 1);
}

void Mlp::Init(Rng* rng, float final_range) {
  for (size_t i = 0; i < layers_.size(); ++i) {
    const Layer& l = layers_[i];
    const bool last = i + 1 == layers_.size();
    const double r = last ? final_range : 1.0 / std::sqrt(static_cast<double>(l.in));
    for (size_t k = l.w; k < l.b + l.out; ++k) params_[k] = static_cast<float>(rng->Uniform(-r, r));
  }
}

namespace {

void Activate(Activation act, Eigen::MatrixXf* z) {
  switch (act) {
    case Activation::kLinear: break;
    case Activation::kRelu: *z = z->cwiseMax(0.0f); break;
    case Activation::kTanh: *z = z->array().tanh(); break;
  }
}

}  // namespace

const Eigen::MatrixXf& Mlp::Forward(const Eigen::Ref<const Eigen::MatrixXf>& x) {
  if (x.rows() != inputs_) throw std::invalid_argument("MLP input has the wrong number of rows");
  acts_[0] = x;
  for (size_t i = 0; i < layers_.size(); ++i) {
    const Layer& l = layers_[i];
    Eigen::Map<const Eigen::MatrixXf> w(params_.data() + l.w, l.out, l.in);
    Eigen::Map<const Eigen::VectorXf> b(params_.data() + l.b, l.out);
    Eigen::MatrixXf& y = acts_[i + 1];
    y.resize(l.out, x.cols());
    y.noalias() = w * acts_[i];
    y.colwise() += b;
    Activate(l.act, &y);
  }
  return acts_.back();
}

void Mlp::Predict(const Eigen::Ref<const Eigen::MatrixXf>& x, Eigen::MatrixXf* y) const {
  Eigen::MatrixXf a = x, next;
  for (const Layer& l : layers_) {
    Eigen::Map<const Eigen::MatrixXf> w(params_.data() + l.w, l.out, l.in);
    Eigen::Map<const Eigen::VectorXf> b(params_.data() + l.b, l.out);
    next.resize(l.out, a.cols());
    next.noalias() = w * a;
    next.colwise() += b;
    Activate(l.act, &next);
    a.swap(next);
  }
  *y = std::move(a);
}

const Eigen::MatrixXf& Mlp::Backward(const Eigen::Ref<const Eigen::MatrixXf>& dy, float* grad) {
  delta_ = dy;
  for (size_t i = layers_.size(); i-- > 0;) {
    const Layer& l = layers_[i];
    const Eigen::MatrixXf& y = acts_[i + 1];
    // dL/dz from dL/dy through the activation (written in terms of its output y).
    switch (l.act) {
      case Activation::kLinear: break;
      case Activation::kRelu: delta_ = (y.array() > 0.0f).select(delta_, 0.0f); break;
      case Activation::kTanh: delta_.array() *= 1.0f - y.array().square(); break;
    }
    Eigen::Map<const Eigen::MatrixXf> w(params_.data() + l.w, l.out, l.in);
    if (grad) {
      Eigen::Map<Eigen::MatrixXf> gw(grad + l.w, l.out, l.in);
      Eigen::Map<Eigen::VectorXf> gb(grad + l.b, l.out);
      gw.noalias() = delta_ * acts_[i].transpose();
      gb = delta_.rowwise().sum();
    }
    dx_.resize(l.in, delta_.cols());
    dx_.noalias() = w.transpose() * delta_;
    delta_.swap(dx_);
  }
  dx_ = delta_;
  return dx_;
}

void Mlp::SoftUpdate(const Mlp& other, float tau) {
  if (other.params_.size() != params_.size()) throw std::invalid_argument("soft update between different shapes");
  Eigen::Map<Eigen::VectorXf> p(params_.data(), params_.size());
  Eigen::Map<const Eigen::VectorXf> q(other.params_.data(), other.params_.size());
  p = tau * q + (1.0f - tau) * p;
}

std::vector<DenseLayer> Mlp::Layers() const {
  std::vector<DenseLayer> out;
  for (const Layer& l : layers_) {
    DenseLayer d;
    d.w = Eigen::Map<const Eigen::MatrixXf>(params_.data() + l.w, l.out, l.in);
    d.b = Eigen::Map<const Eigen::VectorXf>(params_.data() + l.b, l.out);
    d.act = l.act;
    out.push_back(std::move(d));
  }
  return out;
}

void Mlp::SetLayers(const std::vector<DenseLayer>& layers) {
  if (layers.size() != layers_.size()) throw std::invalid_argument("layer count differs from the network's");
  for (size_t i = 0; i < layers.size(); ++i) {
    const Layer& l = layers_[i];
    if (layers[i].w.rows() != l.out || layers[i].w.cols() != l.in || layers[i].b.size() != l.out ||
        layers[i].act != l.act)
      throw std::invalid_argument("layer " + std::to_string(i) + " differs from the network's shape");
    Eigen::Map<Eigen::MatrixXf>(params_.data() + l.w, l.out, l.in) = layers[i].w;
    Eigen::Map<Eigen::VectorXf>(params_.data() + l.b, l.out) = layers[i].b;
  }
}

Adam::Adam(int n, AdamConfig config) : config_(config), m_(n, 0.0f), v_(n, 0.0f) {}

void Adam::Step(float* params, const float* grad) {
  ++t_;
  const double c1 = 1.0 - std::pow(static_cast<double>(config_.beta1), static_cast<double>(t_));
  const double c2 = 1.0 - std::pow(static_cast<double>(config_.beta2), static_cast<double>(t_));
  const float step = static_cast<float>(config_.lr * std::sqrt(c2) / c1);
  const float eps = static_cast<float>(config_.eps * std::sqrt(c2));
  const size_t n = m_.size();
  Eigen::Map<Eigen::VectorXf> p(params, n), m(m_.data(), n), v(v_.data(), n);
  Eigen::Map<const Eigen::VectorXf> g(grad, n);
  m = config_.beta1 * m + (1.0f - config_.beta1) * g;
  v = config_.beta2 * v + (1.0f - config_.beta2) * g.cwiseAbs2();
  p.array() -= step * m.array() / (v.array().sqrt() + eps);
}

}  // namespace alight::learning
