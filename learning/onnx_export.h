// ONNX export of a policy's actor network: normalisation, clip, dense layers and action scaling in
// one graph (input "observation" [N, in], output "action" [N, out]); see docs/onnx.md.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "learning/mlp.h"

namespace alight::learning {

/// What the exported graph computes, in order:
/// a = act_n(...act_1(W_1 * clip((x - mean) / scale, -clip, clip) + b_1)...) * action_scale
struct ActorExport {
  std::vector<DenseLayer> layers;  ///< w is out x in, b is out; act relu, tanh or linear
  Eigen::VectorXf obs_mean;        ///< observation offset, size = layers.front().w.cols()
  Eigen::VectorXf obs_scale;       ///< observation divisor (> 0), same size
  float obs_clip = 5.0f;           ///< clip of the normalised observation (<= 0: no clip)
  Eigen::VectorXf action_scale;    ///< multiplies the last layer's output elementwise (size outputs;
                                   ///< empty or all ones: no scaling node)
  std::string producer_note;       ///< e.g. the policy file and training config; stored in the
                                   ///< model's doc_string and metadata_props["alight.producer_note"]
};

/// The ONNX opset (default domain) that ExportActorOnnx writes: 10, the newest whose Clip takes its
/// bounds as attributes, the only form OpenCV 4.6's importer accepts (docs/onnx.md).
inline constexpr int kActorOnnxOpset = 10;

/// Writes the actor as an ONNX model (IR version 5, opset kActorOnnxOpset; input "observation" float
/// [N, in], output "action" float [N, out], N symbolic) to `path` atomically (PATH.tmp, then rename).
/// The model passes onnx::checker and strict shape inference before it is written. Throws
/// std::runtime_error whose message starts with the path on any failure, including an actor whose
/// sizes do not fit together or that holds a non-finite number (the message names the field).
void ExportActorOnnx(const ActorExport& actor, const std::string& path);

/// What CheckActorOnnx found in a file.
struct ActorOnnxInfo {
  int inputs = 0;             ///< width of "observation"
  int outputs = 0;            ///< width of "action"
  int opset = 0;              ///< default-domain opset imported
  int nodes = 0;              ///< nodes in the graph
  std::string producer_note;  ///< metadata_props["alight.producer_note"] ("" when absent)
};

/// Reads an ONNX file, runs onnx::checker::check_model and strict shape inference on it and checks that
/// it has one float input "observation" [N, in] and one float output "action" [N, out]. Throws
/// std::runtime_error starting with the path when it cannot be read or fails any of these.
ActorOnnxInfo CheckActorOnnx(const std::string& path);

}  // namespace alight::learning
