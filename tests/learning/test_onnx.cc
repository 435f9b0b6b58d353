// ONNX export of the actor: the file passes onnx::checker, loads in OpenCV's dnn module and computes
// what learning::Mlp computes on the normalised observation, to 1e-5 relative.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "learning/mlp.h"
#include "learning/onnx_export.h"
#include "learning/rng.h"
#include "tests/common/temp_dir.h"

namespace {

using alight::learning::Activation;
using alight::learning::ActorExport;
using alight::learning::DenseLayer;
using alight::learning::LayerShape;
using alight::learning::Mlp;
using alight::learning::Rng;

using alight::testing::TempDir;

Eigen::VectorXf Uniform(Rng* rng, int n, double lo, double hi) {
  Eigen::VectorXf v(n);
  for (int i = 0; i < n; ++i) v[i] = static_cast<float>(rng->Uniform(lo, hi));
  return v;
}

// An actor of the given shape with DDPG-initialised weights (then perturbed, so that the last layer is
// not tiny), a non-trivial normalisation and action scale.
ActorExport MakeActor(int inputs, const std::vector<LayerShape>& shape, float clip, bool scale_actions,
                      std::uint64_t seed, Mlp* reference) {
  Rng rng(seed);
  Mlp mlp(inputs, shape);
  mlp.Init(&rng, 0.3f);
  ActorExport a;
  a.layers = mlp.Layers();
  a.obs_mean = Uniform(&rng, inputs, -3.0, 3.0);
  a.obs_scale = Uniform(&rng, inputs, 0.2, 4.0);
  a.obs_clip = clip;
  const int outputs = shape.back().width;
  a.action_scale = scale_actions ? Uniform(&rng, outputs, 0.1, 2.5) : Eigen::VectorXf::Ones(outputs);
  a.producer_note = "test_onnx: seed " + std::to_string(seed);
  *reference = Mlp(inputs, shape);
  reference->SetLayers(a.layers);
  return a;
}

// Observations (inputs x n): most within a few scales of the mean, every fourth far outside the clip.
Eigen::MatrixXf MakeObservations(const ActorExport& a, int n, std::uint64_t seed) {
  Rng rng(seed);
  const int inputs = static_cast<int>(a.obs_mean.size());
  const double reach = a.obs_clip > 0.0f ? 3.0 * a.obs_clip : 6.0;
  Eigen::MatrixXf x(inputs, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < inputs; ++i) {
      const double z = (j % 4 == 3) ? rng.Uniform(-reach, reach) : rng.Normal();
      x(i, j) = static_cast<float>(a.obs_mean[i] + z * a.obs_scale[i]);
    }
  return x;
}

// What the graph should compute, through learning::Mlp (outputs x n).
Eigen::MatrixXf Reference(const ActorExport& a, const Mlp& mlp, const Eigen::MatrixXf& x) {
  Eigen::MatrixXf z = (x.colwise() - a.obs_mean).array().colwise() / a.obs_scale.array();
  if (a.obs_clip > 0.0f) z = z.cwiseMax(-a.obs_clip).cwiseMin(a.obs_clip);
  Eigen::MatrixXf y;
  mlp.Predict(z, &y);
  if (a.action_scale.size() != 0) y = a.action_scale.asDiagonal() * y;
  return y;
}

// The same in double precision, for the report: how far each float implementation is from exact.
Eigen::MatrixXd ReferenceDouble(const ActorExport& a, const Eigen::MatrixXf& x) {
  Eigen::MatrixXd z =
      (x.cast<double>().colwise() - a.obs_mean.cast<double>()).array().colwise() / a.obs_scale.cast<double>().array();
  if (a.obs_clip > 0.0f) z = z.cwiseMax(-a.obs_clip).cwiseMin(a.obs_clip);
  for (const DenseLayer& l : a.layers) {
    Eigen::MatrixXd next = l.w.cast<double>() * z;
    next.colwise() += l.b.cast<double>();
    if (l.act == Activation::kRelu) next = next.cwiseMax(0.0);
    if (l.act == Activation::kTanh) next = next.array().tanh().matrix();
    z.swap(next);
  }
  if (a.action_scale.size() != 0) z = a.action_scale.cast<double>().asDiagonal() * z;
  return z;
}

double MaxAbsDiff(const Eigen::MatrixXf& a, const Eigen::MatrixXd& b) {
  return (a.cast<double>() - b).cwiseAbs().maxCoeff();
}

// Runs the ONNX file on x (inputs x n, i.e. n x inputs row-major) through OpenCV's dnn module.
Eigen::MatrixXf RunOpenCv(cv::dnn::Net* net, const Eigen::MatrixXf& x) {
  const int n = static_cast<int>(x.cols()), inputs = static_cast<int>(x.rows());
  const cv::Mat blob(n, inputs, CV_32F, const_cast<float*>(x.data()));
  net->setInput(blob, "observation");
  const cv::Mat out = net->forward("action");
  REQUIRE(out.type() == CV_32F);
  REQUIRE(out.dims == 2);
  REQUIRE(out.size[0] == n);
  Eigen::MatrixXf y(out.size[1], n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < out.size[1]; ++i) y(i, j) = out.at<float>(j, i);
  return y;
}

struct Errors {
  double max_abs = 0.0;
  double max_rel = 0.0;        // d / max(|ref|, scale): what the test bounds
  double max_rel_plain = 0.0;  // d / |ref| over outputs with |ref| >= 0.01 scale (reported)
};

// |onnx - ref| <= 1e-5 * max(|ref|, action scale of that output): relative to the value or to the output's
// range, whichever is larger. Near zero the last layer's sum cancels (300 terms of order 1 summing to 0.03),
// and two float implementations that add in different orders agree only to ~1e-7 of the terms there.
Errors Compare(const Eigen::MatrixXf& got, const Eigen::MatrixXf& want, const ActorExport& a) {
  REQUIRE(got.rows() == want.rows());
  REQUIRE(got.cols() == want.cols());
  Errors e;
  for (Eigen::Index j = 0; j < want.cols(); ++j)
    for (Eigen::Index i = 0; i < want.rows(); ++i) {
      const double scale = a.action_scale.size() != 0 ? a.action_scale[i] : 1.0;
      const double ref = want(i, j), d = std::abs(static_cast<double>(got(i, j)) - ref);
      const double denom = std::max(std::abs(ref), scale);
      INFO("output " << i << " of sample " << j << ": onnx " << got(i, j) << ", reference " << ref);
      REQUIRE(std::isfinite(got(i, j)));
      REQUIRE(d <= 1e-5 * denom);
      e.max_abs = std::max(e.max_abs, d);
      e.max_rel = std::max(e.max_rel, d / denom);
      if (std::abs(ref) >= 0.01 * scale) e.max_rel_plain = std::max(e.max_rel_plain, d / std::abs(ref));
    }
  return e;
}

struct Case {
  const char* name;
  int inputs;
  std::vector<LayerShape> shape;
  float clip;
  bool scale_actions;
};

}  // namespace

TEST_CASE("ONNX actor export matches Mlp through OpenCV dnn", "[onnx]") {
  cv::setNumThreads(1);
  const std::vector<Case> cases = {
      {"paper 9-300-300-2",
       9,
       {{300, Activation::kRelu}, {300, Activation::kRelu}, {2, Activation::kTanh}},
       5.0f,
       true},
      {"13-64-64-2", 13, {{64, Activation::kTanh}, {64, Activation::kRelu}, {2, Activation::kTanh}}, 1.5f, true},
      {"7-32-3 linear out, no clip, unit scale", 7, {{32, Activation::kRelu}, {3, Activation::kLinear}}, 0.0f, false},
      {"4-1 single linear layer", 4, {{1, Activation::kLinear}}, 2.0f, true},
  };
  const TempDir dir("onnx");
  std::uint64_t seed = 1;
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      Mlp mlp;
      const ActorExport actor = MakeActor(c.inputs, c.shape, c.clip, c.scale_actions, seed, &mlp);
      const std::string path = dir.File("actor.onnx");
      alight::learning::ExportActorOnnx(actor, path);
      REQUIRE(std::filesystem::exists(path));
      REQUIRE_FALSE(std::filesystem::exists(path + ".tmp"));

      // The checker (and strict shape inference) passes on the file as written.
      const auto info = alight::learning::CheckActorOnnx(path);
      CHECK(info.inputs == c.inputs);
      CHECK(info.outputs == c.shape.back().width);
      CHECK(info.opset == alight::learning::kActorOnnxOpset);
      CHECK(info.producer_note == actor.producer_note);
      // Sub, Div, [Clip], per layer Gemm and [Relu|Tanh], [Mul]: identities are left out.
      int nodes = 2 + (c.clip > 0.0f ? 1 : 0) + (c.scale_actions ? 1 : 0);
      for (const LayerShape& l : c.shape) nodes += l.act == Activation::kLinear ? 1 : 2;
      CHECK(info.nodes == nodes);

      cv::dnn::Net net = cv::dnn::readNetFromONNX(path);
      REQUIRE_FALSE(net.empty());
      Errors worst;
      double opencv_vs_exact = 0.0, mlp_vs_exact = 0.0;
      for (int n : {1, 5, 64}) {  // one batch size after another on the same net: N is symbolic
        const Eigen::MatrixXf x = MakeObservations(actor, n, seed * 100 + static_cast<std::uint64_t>(n));
        const Eigen::MatrixXf got = RunOpenCv(&net, x), want = Reference(actor, mlp, x);
        const Eigen::MatrixXd exact = ReferenceDouble(actor, x);
        opencv_vs_exact = std::max(opencv_vs_exact, MaxAbsDiff(got, exact));
        mlp_vs_exact = std::max(mlp_vs_exact, MaxAbsDiff(want, exact));
        const Errors e = Compare(got, want, actor);
        worst.max_abs = std::max(worst.max_abs, e.max_abs);
        worst.max_rel = std::max(worst.max_rel, e.max_rel);
        worst.max_rel_plain = std::max(worst.max_rel_plain, e.max_rel_plain);
      }
      std::printf(
          "[onnx] %-38s OpenCV vs Mlp: max abs %.2g, rel %.2g (%.2g where |ref| >= 1%% of range); "
          "vs double: OpenCV %.2g, Mlp %.2g; %ju bytes\n",
          c.name, worst.max_abs, worst.max_rel, worst.max_rel_plain, opencv_vs_exact, mlp_vs_exact,
          static_cast<std::uintmax_t>(std::filesystem::file_size(path)));
    }
    ++seed;
  }
}

TEST_CASE("ONNX export: the clip is in the graph", "[onnx]") {
  // With the weights of a 1-1 linear actor, the output is the clipped, normalised input itself.
  ActorExport a;
  a.layers.push_back({Eigen::MatrixXf::Constant(1, 1, 1.0f), Eigen::VectorXf::Zero(1), Activation::kLinear});
  a.obs_mean = Eigen::VectorXf::Constant(1, 2.0f);
  a.obs_scale = Eigen::VectorXf::Constant(1, 0.5f);
  a.obs_clip = 3.0f;
  a.action_scale = Eigen::VectorXf::Constant(1, 10.0f);
  const TempDir dir("onnx");
  const std::string path = dir.File("identity.onnx");
  alight::learning::ExportActorOnnx(a, path);
  cv::dnn::Net net = cv::dnn::readNetFromONNX(path);
  Eigen::MatrixXf x(1, 5);
  x << 2.0f, 2.5f, 1.0f, 100.0f, -100.0f;  // normalised: 0, 1, -2, clipped to 3, clipped to -3
  const Eigen::MatrixXf y = RunOpenCv(&net, x);
  CHECK(y(0, 0) == Approx(0.0f).margin(1e-6));
  CHECK(y(0, 1) == Approx(10.0f));
  CHECK(y(0, 2) == Approx(-20.0f));
  CHECK(y(0, 3) == Approx(30.0f));
  CHECK(y(0, 4) == Approx(-30.0f));
}

TEST_CASE("ONNX export errors name the path and the field", "[onnx]") {
  Mlp mlp;
  ActorExport a = MakeActor(9, {{16, Activation::kRelu}, {2, Activation::kTanh}}, 5.0f, true, 7, &mlp);
  const TempDir dir("onnx");

  SECTION("a directory that does not exist") {
    const std::string bad = dir.File("no/such/dir/actor.onnx");
    REQUIRE_THROWS_AS(alight::learning::ExportActorOnnx(a, bad), std::runtime_error);
    REQUIRE_THROWS_WITH(alight::learning::ExportActorOnnx(a, bad), Catch::Contains(bad));
  }
  SECTION("sizes that do not fit") {
    const std::string path = dir.File("actor.onnx");
    a.obs_mean.resize(8);
    REQUIRE_THROWS_WITH(alight::learning::ExportActorOnnx(a, path),
                        Catch::Contains(path) && Catch::Contains("obs_mean"));
    REQUIRE_FALSE(std::filesystem::exists(path));
    REQUIRE_FALSE(std::filesystem::exists(path + ".tmp"));
  }
  SECTION("a zero scale, a NaN weight, a mismatched layer") {
    const std::string path = dir.File("actor.onnx");
    ActorExport b = a;
    b.obs_scale[3] = 0.0f;
    REQUIRE_THROWS_WITH(alight::learning::ExportActorOnnx(b, path), Catch::Contains("obs_scale[3]"));
    b = a;
    b.layers[1].w(1, 4) = std::nanf("");
    REQUIRE_THROWS_WITH(alight::learning::ExportActorOnnx(b, path), Catch::Contains("layers[1].w(1, 4) (nan)"));
    b = a;
    b.layers[1].w.resize(2, 15);
    REQUIRE_THROWS_WITH(alight::learning::ExportActorOnnx(b, path), Catch::Contains("layers[1].w has 15 columns"));
    b = a;
    b.action_scale.resize(3);
    REQUIRE_THROWS_WITH(alight::learning::ExportActorOnnx(b, path), Catch::Contains("action_scale"));
    REQUIRE_FALSE(std::filesystem::exists(path));
  }
  SECTION("the checker rejects a file that is not an ONNX model") {
    const std::string path = dir.File("garbage.onnx");
    std::ofstream(path) << "this is not a protobuf message\n";
    REQUIRE_THROWS_WITH(alight::learning::CheckActorOnnx(path), Catch::Contains(path));
    REQUIRE_THROWS_WITH(alight::learning::CheckActorOnnx(dir.File("missing.onnx")), Catch::Contains("missing.onnx"));
  }
}
