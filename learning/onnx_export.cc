// ONNX export of the actor through Debian's libonnx (1.12): its generated protobuf classes
// (onnx/onnx_pb.h, libonnx_proto) build the ModelProto and onnx::checker plus strict shape inference
// validate it. That route was chosen over generating C++ from onnx.proto with protoc or hand-encoding
// the wire format because the installed headers match the installed libprotobuf (3.21.12) and give
// the checker for free; the ONNX CMake package exports them as the targets onnx and onnx_proto.
#include "learning/onnx_export.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <utility>

#include <onnx/checker.h>
#include <onnx/defs/schema.h>
#include <onnx/onnx_pb.h>
#include <onnx/shape_inference/implementation.h>

#include "common/atomic_file.h"

namespace alight::learning {
namespace {

static_assert(std::endian::native == std::endian::little, "ONNX raw_data is little-endian");

// IR version 5 (ONNX 1.5, the release of opset 10): initializers need not be graph inputs (IR >= 4),
// and every runtime that knows opset 10 reads it.
constexpr int kIrVersion = 5;

// An actor that cannot be exported: the message names the field; the caller prefixes the path.
struct BadActor : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string FloatText(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The first non-finite entry of `v`, or -1.
template <typename Derived>
Eigen::Index FirstNonFinite(const Eigen::DenseBase<Derived>& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v.derived().reshaped()(i))) return i;
  return -1;
}

// Names a vector's entry name[i] and a matrix's name(row, col).
template <typename Derived>
void RequireFinite(const Eigen::DenseBase<Derived>& v, const std::string& name) {
  const Eigen::Index i = FirstNonFinite(v);
  if (i < 0) return;
  std::string message = name;  // appended piecewise: GCC 12's -Wrestrict misfires on "(" + std::string
  if (v.cols() == 1) {
    message.append("[").append(std::to_string(i)).append("]");
  } else {
    message.append("(").append(std::to_string(i % v.rows())).append(", ");
    message.append(std::to_string(i / v.rows())).append(")");
  }
  message.append(" (").append(FloatText(v.derived().reshaped()(i))).append(") must be finite");
  throw BadActor(message);
}

bool AllOnes(const Eigen::VectorXf& v) { return (v.array() == 1.0f).all(); }

void Validate(const ActorExport& a) {
  if (a.layers.empty()) throw BadActor("layers is empty: an actor needs at least one layer");
  Eigen::Index in = a.layers.front().w.cols();
  if (in <= 0) throw BadActor("layers[0].w has no columns (inputs)");
  for (size_t i = 0; i < a.layers.size(); ++i) {
    const DenseLayer& l = a.layers[i];
    const std::string name = "layers[" + std::to_string(i) + "]";
    if (l.w.rows() <= 0) throw BadActor(name + ".w has no rows (outputs)");
    if (l.w.cols() != in)
      throw BadActor(name + ".w has " + std::to_string(l.w.cols()) + " columns, the layer before gives " +
                     std::to_string(in));
    if (l.b.size() != l.w.rows())
      throw BadActor(name + ".b has " + std::to_string(l.b.size()) + " entries, w has " + std::to_string(l.w.rows()) +
                     " rows");
    RequireFinite(l.w, name + ".w");
    RequireFinite(l.b, name + ".b");
    in = l.w.rows();
  }
  const Eigen::Index inputs = a.layers.front().w.cols(), outputs = in;
  if (a.obs_mean.size() != inputs)
    throw BadActor("obs_mean has " + std::to_string(a.obs_mean.size()) + " entries, the actor takes " +
                   std::to_string(inputs) + " inputs");
  if (a.obs_scale.size() != inputs)
    throw BadActor("obs_scale has " + std::to_string(a.obs_scale.size()) + " entries, the actor takes " +
                   std::to_string(inputs) + " inputs");
  RequireFinite(a.obs_mean, "obs_mean");
  RequireFinite(a.obs_scale, "obs_scale");
  for (Eigen::Index i = 0; i < inputs; ++i)
    if (!(a.obs_scale[i] > 0.0f))
      throw BadActor("obs_scale[" + std::to_string(i) + "] (" + FloatText(a.obs_scale[i]) + ") must be > 0");
  if (std::isnan(a.obs_clip) || std::isinf(a.obs_clip))
    throw BadActor("obs_clip (" + FloatText(a.obs_clip) + ") must be finite (<= 0: no clip)");
  if (a.action_scale.size() != 0 && a.action_scale.size() != outputs)
    throw BadActor("action_scale has " + std::to_string(a.action_scale.size()) + " entries, the actor gives " +
                   std::to_string(outputs) + " outputs");
  RequireFinite(a.action_scale, "action_scale");
}

// A float initializer of the given shape; `data` holds prod(dims) floats in row-major order.
void AddInitializer(onnx::GraphProto* g, const std::string& name, std::vector<std::int64_t> dims, const float* data,
                    size_t count, const std::string& doc) {
  onnx::TensorProto* t = g->add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  for (std::int64_t d : dims) t->add_dims(d);
  t->set_raw_data(std::string(reinterpret_cast<const char*>(data), count * sizeof(float)));
  t->set_doc_string(doc);
}

onnx::NodeProto* AddNode(onnx::GraphProto* g, const std::string& op, std::vector<std::string> inputs,
                         const std::string& output, const std::string& doc) {
  onnx::NodeProto* n = g->add_node();
  n->set_op_type(op);
  n->set_name(output);
  for (auto& in : inputs) n->add_input(std::move(in));
  n->add_output(output);
  n->set_doc_string(doc);
  return n;
}

void AddFloatAttribute(onnx::NodeProto* n, const std::string& name, float value) {
  onnx::AttributeProto* a = n->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::FLOAT);
  a->set_f(value);
}

// A float [N, width] value with a symbolic batch dimension.
void SetBatchTensorType(onnx::ValueInfoProto* v, const std::string& name, std::int64_t width, const std::string& doc) {
  v->set_name(name);
  v->set_doc_string(doc);
  onnx::TypeProto::Tensor* t = v->mutable_type()->mutable_tensor_type();
  t->set_elem_type(onnx::TensorProto::FLOAT);
  t->mutable_shape()->add_dim()->set_dim_param("N");
  t->mutable_shape()->add_dim()->set_dim_value(width);
}

void AddMetadata(onnx::ModelProto* m, const std::string& key, const std::string& value) {
  onnx::StringStringEntryProto* e = m->add_metadata_props();
  e->set_key(key);
  e->set_value(value);
}

onnx::ModelProto BuildModel(const ActorExport& a) {
  const std::int64_t inputs = a.layers.front().w.cols();
  const std::int64_t outputs = a.layers.back().w.rows();
  const bool scale_actions = a.action_scale.size() != 0 && !AllOnes(a.action_scale);

  onnx::ModelProto m;
  m.set_ir_version(kIrVersion);
  m.set_producer_name("alight");
  m.set_domain("alight.learning");
  m.set_model_version(1);
  m.set_doc_string(a.producer_note.empty() ? "alight actor" : a.producer_note);
  onnx::OperatorSetIdProto* opset = m.add_opset_import();
  opset->set_domain("");
  opset->set_version(kActorOnnxOpset);
  AddMetadata(&m, "alight.producer_note", a.producer_note);
  AddMetadata(&m, "alight.obs_clip", FloatText(a.obs_clip));
  AddMetadata(&m, "alight.graph",
              "action = act_n(...act_1(W_1 * clip((observation - obs_mean) / obs_scale, -obs_clip, obs_clip) "
              "+ b_1)...) * action_scale");

  onnx::GraphProto* g = m.mutable_graph();
  g->set_name("alight_actor");
  g->set_doc_string("policy actor: observation normalisation, dense layers, action scaling");
  SetBatchTensorType(g->add_input(), "observation", inputs, "raw observation, one row per sample");
  SetBatchTensorType(g->add_output(), "action", outputs, "action, one row per sample");

  // The name of the last node's output is "action", whichever node that is.
  const int last_layer = static_cast<int>(a.layers.size()) - 1;
  auto final_name = [](bool is_last, std::string name) { return is_last ? std::string("action") : name; };

  // Observation normalisation: (x - mean) / scale, then the clip.
  AddInitializer(g, "obs_mean", {inputs}, a.obs_mean.data(), static_cast<size_t>(inputs), "observation offset");
  AddInitializer(g, "obs_scale", {inputs}, a.obs_scale.data(), static_cast<size_t>(inputs), "observation divisor");
  AddNode(g, "Sub", {"observation", "obs_mean"}, "obs_centred", "observation - obs_mean");
  AddNode(g, "Div", {"obs_centred", "obs_scale"}, "obs_normalised", "(observation - obs_mean) / obs_scale");
  std::string x = "obs_normalised";
  if (a.obs_clip > 0.0f) {
    // Clip-6 takes its bounds as attributes (Clip-11 and later take inputs, which OpenCV 4.6 rejects).
    onnx::NodeProto* clip = AddNode(g, "Clip", {x}, "obs_clipped", "clip to [-obs_clip, obs_clip]");
    AddFloatAttribute(clip, "min", -a.obs_clip);
    AddFloatAttribute(clip, "max", a.obs_clip);
    x = "obs_clipped";
  }

  // Dense layers: Gemm(x, W, b, transB=1) = x W^T + b with W stored out x in, then the activation.
  for (int i = 0; i <= last_layer; ++i) {
    const DenseLayer& l = a.layers[static_cast<size_t>(i)];
    const std::string p = "layer" + std::to_string(i);
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> w = l.w;
    AddInitializer(g, p + ".weight", {w.rows(), w.cols()}, w.data(), static_cast<size_t>(w.size()), "out x in");
    AddInitializer(g, p + ".bias", {l.b.size()}, l.b.data(), static_cast<size_t>(l.b.size()), "out");
    const bool is_last = i == last_layer;
    const bool has_act = l.act != Activation::kLinear;
    const std::string linear = final_name(is_last && !has_act && !scale_actions, p + ".linear");
    onnx::NodeProto* gemm = AddNode(g, "Gemm", {x, p + ".weight", p + ".bias"}, linear, p + ": x W^T + b");
    onnx::AttributeProto* trans_b = gemm->add_attribute();
    trans_b->set_name("transB");
    trans_b->set_type(onnx::AttributeProto::INT);
    trans_b->set_i(1);
    x = linear;
    if (has_act) {
      const std::string out = final_name(is_last && !scale_actions, p + ".out");
      AddNode(g, l.act == Activation::kRelu ? "Relu" : "Tanh", {x}, out, p + ": " + ActivationName(l.act));
      x = out;
    }
  }

  // Action scaling.
  if (scale_actions) {
    AddInitializer(g, "action_scale", {outputs}, a.action_scale.data(), static_cast<size_t>(outputs),
                   "per-output action scale");
    AddNode(g, "Mul", {x, "action_scale"}, "action", "scaled action");
  }
  return m;
}

// onnx::checker, then strict shape inference on a copy (so that the file holds no inferred value_info).
void CheckModel(const onnx::ModelProto& m) {
  onnx::checker::check_model(m);
  onnx::ModelProto copy = m;
  onnx::ShapeInferenceOptions options(/*check_type_val=*/true, /*strict_mode_val=*/1);
  onnx::shape_inference::InferShapes(copy, onnx::OpSchemaRegistry::Instance(), options);
}

// The graph's one input or output, as [N, width] float; throws when it is not.
std::int64_t BatchWidth(const google::protobuf::RepeatedPtrField<onnx::ValueInfoProto>& values, const std::string& name,
                        const char* what) {
  if (values.size() != 1 || values[0].name() != name)
    throw std::runtime_error(std::string("the graph must have one ") + what + " named \"" + name + "\"");
  const onnx::TypeProto& type = values[0].type();
  if (!type.has_tensor_type() || type.tensor_type().elem_type() != onnx::TensorProto::FLOAT ||
      type.tensor_type().shape().dim_size() != 2 || !type.tensor_type().shape().dim(1).has_dim_value())
    throw std::runtime_error("\"" + name + "\" must be a float tensor [N, width]");
  return type.tensor_type().shape().dim(1).dim_value();
}

}  // namespace

void ExportActorOnnx(const ActorExport& actor, const std::string& path) {
  std::string bytes;
  try {
    Validate(actor);
    const onnx::ModelProto model = BuildModel(actor);
    CheckModel(model);
    if (!model.SerializeToString(&bytes)) throw std::runtime_error("protobuf serialisation failed");
  } catch (const BadActor& e) {
    throw std::runtime_error(path + ": cannot export the actor: " + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": the exported model does not validate: " + e.what());
  }
  common::WriteFileAtomic(path, bytes);  // throws naming the path
}

ActorOnnxInfo CheckActorOnnx(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  onnx::ModelProto m;
  if (!m.ParseFromIstream(&in)) throw std::runtime_error(path + ": not an ONNX model (protobuf parse failed)");
  ActorOnnxInfo info;
  try {
    CheckModel(m);
    info.inputs = static_cast<int>(BatchWidth(m.graph().input(), "observation", "input"));
    info.outputs = static_cast<int>(BatchWidth(m.graph().output(), "action", "output"));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  for (const auto& o : m.opset_import())
    if (o.domain().empty() || o.domain() == "ai.onnx") info.opset = static_cast<int>(o.version());
  info.nodes = m.graph().node_size();
  for (const auto& e : m.metadata_props())
    if (e.key() == "alight.producer_note") info.producer_note = e.value();
  return info;
}

}  // namespace alight::learning
