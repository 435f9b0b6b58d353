// Policy files: YAML out and in, and PolicyPilot.
#include "learning/policy_file.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "common/atomic_file.h"
#include "common/input_error.h"

namespace alight::learning {

Eigen::Vector2f Policy::Act(const Eigen::VectorXf& obs, Eigen::VectorXf* state) const {
  Eigen::MatrixXf x = ((obs - obs_mean).cwiseQuotient(obs_scale)).cwiseMax(-obs_clip).cwiseMin(obs_clip);
  Eigen::MatrixXf y;
  if (recurrent()) {
    if (!state || state->size() != memory.hidden())
      throw std::logic_error("a recurrent policy acts with its state (memory.hidden() values)");
    Eigen::MatrixXf next;
    memory.Predict(x, *state, &next);
    *state = next.col(0);
    Eigen::MatrixXf in(x.rows() + memory.hidden(), 1);
    in.topRows(x.rows()) = x;
    in.bottomRows(memory.hidden()) = next;
    actor.Predict(in, &y);
  } else {
    actor.Predict(x, &y);
  }
  return {y(0, 0), y(1, 0)};
}

namespace {

void AppendFloat(std::string* out, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, r.ptr);
}

template <typename V>
std::string FloatList(const V& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    AppendFloat(&s, v[i]);
  }
  return s + "]";
}

std::string Quoted(const std::string& s) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << s;
  return e.c_str();
}

}  // namespace

void SavePolicy(const Policy& p, const std::string& path) {
  std::ostringstream o;
  o << "# alight policy file (docs/policy-format.md): fly it with --pilot policy:FILE\n"
    << "format: alight-policy\nversion: 1\n"
    << "observation: " << ObservationKindName(p.observation) << "\n";
  // Absent means none: files written before residual policies stay valid.
  if (p.base.pilot != BasePilot::kNone) {
    std::string scale;
    AppendFloat(&scale, p.base.residual_scale);
    o << "base_pilot: " << BasePilotName(p.base.pilot) << "\nresidual_scale: " << scale << "\n";
  }
  o << "inputs: " << p.actor.inputs() - p.memory.hidden() << "\noutputs: " << p.actor.outputs() << "\n"
    << "normalisation:\n  mean: " << FloatList(p.obs_mean) << "\n  scale: " << FloatList(p.obs_scale) << "\n  clip: ";
  std::string clip;
  AppendFloat(&clip, p.obs_clip);
  o << clip << "\n";
  if (p.recurrent()) {
    // Absent means memoryless: files written before recurrent actors stay valid.
    const GruWeights g = p.memory.Weights();
    auto matrix = [&](const char* key, const Eigen::MatrixXf& m) {
      Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
      o << "  " << key << ": " << FloatList(Eigen::Map<const Eigen::VectorXf>(r.data(), r.size())) << "\n";
    };
    o << "memory:\n  kind: gru\n  units: " << p.memory.hidden() << "\n";
    matrix("input_weights", g.w_input);
    matrix("hidden_weights", g.w_hidden);
    o << "  input_bias: " << FloatList(g.b_input) << "\n  hidden_bias: " << FloatList(g.b_hidden) << "\n";
  }
  o << "actor:\n";
  for (const DenseLayer& l : p.actor.Layers()) {
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> w = l.w;
    o << "  - activation: " << ActivationName(l.act) << "\n    rows: " << l.w.rows() << "\n    cols: " << l.w.cols()
      << "\n    weights: " << FloatList(Eigen::Map<const Eigen::VectorXf>(w.data(), w.size()))
      << "\n    bias: " << FloatList(l.b) << "\n";
  }
  o << "training:\n  scenarios: [";
  for (size_t i = 0; i < p.scenarios.size(); ++i) o << (i ? ", " : "") << Quoted(p.scenarios[i]);
  o << "]\n  episodes: " << p.episodes << "\n  seed: " << p.seed << "\n  revision: " << Quoted(p.revision)
    << "\n  wall_s: " << p.wall_s << "\n  config:\n";
  std::istringstream cfg(p.config_yaml);
  for (std::string line; std::getline(cfg, line);) o << "    " << line << "\n";
  common::WriteFileAtomic(path, o.str());
}

namespace {

[[noreturn]] void Bad(const std::string& path, const YAML::Node& n, const std::string& key, const std::string& rule) {
  const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
  throw common::InputError(path + (line > 0 ? ":" + std::to_string(line) : "") + ": " + key + " " + rule);
}

YAML::Node Need(const std::string& path, const YAML::Node& parent, const std::string& key) {
  const YAML::Node n = parent[key];
  if (!n.IsDefined()) Bad(path, parent, key, "is missing");
  return n;
}

Eigen::VectorXf Floats(const std::string& path, const YAML::Node& n, const std::string& key, Eigen::Index size) {
  if (!n.IsSequence()) Bad(path, n, key, "must be a list of numbers");
  if (static_cast<Eigen::Index>(n.size()) != size)
    Bad(path, n, key, "(" + std::to_string(n.size()) + " values) must have " + std::to_string(size));
  Eigen::VectorXf v(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    try {
      v[i] = n[static_cast<size_t>(i)].as<float>();
    } catch (const YAML::Exception&) {
      Bad(path, n[static_cast<size_t>(i)], key + "[" + std::to_string(i) + "]", "must be a number");
    }
    if (!std::isfinite(v[i])) Bad(path, n, key + "[" + std::to_string(i) + "]", "must be finite");
  }
  return v;
}

/// The file's YAML; throws common::InputError where it cannot be read or parsed.
YAML::Node ReadPolicyYaml(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw common::InputError(path + ": cannot read the policy file");
  } catch (const YAML::Exception& e) {
    throw common::InputError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
}

/// format: alight-policy and version: 1.
void CheckFormat(const std::string& path, const YAML::Node& root) {
  if (!root.IsMap() || !root["format"] || root["format"].as<std::string>() != "alight-policy")
    Bad(path, root, "format", "must be alight-policy (is this a policy file?)");
  if (Need(path, root, "version").as<int>() != 1) Bad(path, root["version"], "version", "must be 1");
}

/// The observation kind into *p; returns its name.
std::string ReadObservation(const std::string& path, const YAML::Node& root, Policy* p) {
  const std::string obs = Need(path, root, "observation").as<std::string>();
  if (obs != "paper" && obs != "extended" && obs != "estimated" && obs != "history")
    Bad(path, root["observation"], "observation (" + obs + ")", "must be paper, extended, estimated or history");
  p->observation = ObservationKindFromName(obs);
  return obs;
}

/// base_pilot and residual_scale into *p, where base_pilot is given.
void ReadBasePilot(const std::string& path, const YAML::Node& root, Policy* p) {
  if (!root["base_pilot"]) return;
  const std::string base = root["base_pilot"].as<std::string>();
  if (base != "none" && base != "pid")
    Bad(path, root["base_pilot"], "base_pilot (" + base + ")", "must be none or pid");
  p->base.pilot = BasePilotFromName(base);
  p->base.residual_scale = Need(path, root, "residual_scale").as<float>();
  if (!(p->base.residual_scale > 0.0f && p->base.residual_scale <= 1.0f))
    Bad(path, root["residual_scale"], "residual_scale (" + root["residual_scale"].as<std::string>() + ")",
        "must be in (0, 1]");
}

/// inputs (what the observation `obs` and the base pilot make) and outputs (2).
std::pair<int, int> ReadSizes(const std::string& path, const YAML::Node& root, const Policy& p,
                              const std::string& obs) {
  const int inputs = Need(path, root, "inputs").as<int>();
  const int outputs = Need(path, root, "outputs").as<int>();
  if (inputs != PolicyInputs(p.observation, p.base.pilot))
    Bad(path, root["inputs"], "inputs (" + std::to_string(inputs) + ")",
        "must be " + std::to_string(PolicyInputs(p.observation, p.base.pilot)) + " for the " + obs + " observation" +
            (p.base.pilot == BasePilot::kNone ? "" : " and the base pilot's command"));
  if (outputs != 2) Bad(path, root["outputs"], "outputs (" + std::to_string(outputs) + ")", "must be 2 (roll, pitch)");
  return {inputs, outputs};
}

/// normalisation: mean, scale (> 0) and clip (> 0) for `inputs` values, into *p.
void ReadNormalisation(const std::string& path, const YAML::Node& root, int inputs, Policy* p) {
  const YAML::Node norm = Need(path, root, "normalisation");
  p->obs_mean = Floats(path, Need(path, norm, "mean"), "normalisation.mean", inputs);
  p->obs_scale = Floats(path, Need(path, norm, "scale"), "normalisation.scale", inputs);
  for (int i = 0; i < inputs; ++i)
    if (!(p->obs_scale[i] > 0))
      Bad(path, norm["scale"], "normalisation.scale[" + std::to_string(i) + "]", "must be > 0");
  p->obs_clip = Need(path, norm, "clip").as<float>();
  if (!(p->obs_clip > 0)) Bad(path, norm["clip"], "normalisation.clip", "must be > 0");
}

/// Layer `where` (actor[k]), fed by `in` values.
DenseLayer ReadLayer(const std::string& path, const YAML::Node& l, const std::string& where, int in) {
  DenseLayer d;
  const std::string act = Need(path, l, "activation").as<std::string>();
  try {
    d.act = ActivationFromName(act);
  } catch (const std::invalid_argument&) {
    Bad(path, l["activation"], where + ".activation (" + act + ")", "must be linear, relu or tanh");
  }
  const int rows = Need(path, l, "rows").as<int>(), cols = Need(path, l, "cols").as<int>();
  if (cols != in)
    Bad(path, l["cols"], where + ".cols (" + std::to_string(cols) + ")",
        "must be " + std::to_string(in) + " (the previous layer's rows)");
  if (rows < 1 || rows > 4096)
    Bad(path, l["rows"], where + ".rows (" + std::to_string(rows) + ")", "must be in [1, 4096]");
  const Eigen::VectorXf w =
      Floats(path, Need(path, l, "weights"), where + ".weights", static_cast<Eigen::Index>(rows) * cols);
  d.w = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(w.data(), rows, cols);
  d.b = Floats(path, Need(path, l, "bias"), where + ".bias", rows);
  return d;
}

/// The actor's layers, from `inputs` to `outputs` values.
Mlp ReadActor(const std::string& path, const YAML::Node& root, int inputs, int outputs) {
  const YAML::Node layers = Need(path, root, "actor");
  if (!layers.IsSequence() || layers.size() == 0) Bad(path, layers, "actor", "must be a list of layers");
  std::vector<LayerShape> shape;
  std::vector<DenseLayer> dense;
  int in = inputs;
  for (size_t k = 0; k < layers.size(); ++k) {
    DenseLayer d = ReadLayer(path, layers[k], "actor[" + std::to_string(k) + "]", in);
    const int rows = static_cast<int>(d.w.rows());
    shape.push_back({rows, d.act});
    dense.push_back(std::move(d));
    in = rows;
  }
  if (in != outputs) Bad(path, layers, "actor", "must end in " + std::to_string(outputs) + " outputs");
  Mlp actor(inputs, shape);
  actor.SetLayers(dense);
  return actor;
}

/// memory: (a recurrent actor's GRU over `inputs` values), where given (an empty GRU: none).
Gru ReadMemory(const std::string& path, const YAML::Node& root, int inputs) {
  const YAML::Node m = root["memory"];
  if (!m) return Gru();
  if (!m.IsMap()) Bad(path, m, "memory", "must be a map (kind, units, weights)");
  const std::string kind = Need(path, m, "kind").as<std::string>();
  if (kind != "gru") Bad(path, m["kind"], "memory.kind (" + kind + ")", "must be gru");
  const int units = Need(path, m, "units").as<int>();
  if (units < 1 || units > 1024)
    Bad(path, m["units"], "memory.units (" + std::to_string(units) + ")", "must be in [1, 1024]");
  auto matrix = [&](const char* key, int rows, int cols) -> Eigen::MatrixXf {
    const Eigen::VectorXf v =
        Floats(path, Need(path, m, key), std::string("memory.") + key, static_cast<Eigen::Index>(rows) * cols);
    return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data(), rows,
                                                                                                   cols);
  };
  GruWeights g;
  g.w_input = matrix("input_weights", 3 * units, inputs);
  g.w_hidden = matrix("hidden_weights", 3 * units, units);
  g.b_input = Floats(path, Need(path, m, "input_bias"), "memory.input_bias", 3 * units);
  g.b_hidden = Floats(path, Need(path, m, "hidden_bias"), "memory.hidden_bias", 3 * units);
  Gru gru(inputs, units);
  gru.SetWeights(g);
  return gru;
}

/// The provenance (training:), each key optional.
void ReadTraining(const YAML::Node& root, Policy* p) {
  if (const YAML::Node t = root["training"]; t && t.IsMap()) {
    if (t["scenarios"]) p->scenarios = t["scenarios"].as<std::vector<std::string>>();
    if (t["episodes"]) p->episodes = t["episodes"].as<long long>();
    if (t["seed"]) p->seed = t["seed"].as<std::uint64_t>();
    if (t["revision"]) p->revision = t["revision"].as<std::string>();
    if (t["wall_s"]) p->wall_s = t["wall_s"].as<double>();
    if (t["config"]) {
      YAML::Emitter e;
      e << t["config"];
      p->config_yaml = std::string(e.c_str()) + "\n";
    }
  }
}

}  // namespace

Policy LoadPolicy(const std::string& path) {
  const YAML::Node root = ReadPolicyYaml(path);
  try {
    Policy p;
    CheckFormat(path, root);
    const std::string obs = ReadObservation(path, root, &p);
    ReadBasePilot(path, root, &p);
    const auto [inputs, outputs] = ReadSizes(path, root, p, obs);
    ReadNormalisation(path, root, inputs, &p);
    p.memory = ReadMemory(path, root, inputs);
    p.actor = ReadActor(path, root, inputs + p.memory.hidden(), outputs);
    ReadTraining(root, &p);
    return p;
  } catch (const YAML::Exception& e) {
    throw common::InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

namespace {

/// A policy's actor as a pilot's function; a recurrent one keeps its GRU state in the function (a pilot
/// flies one episode, so the state starts at zeros with it).
ActorFunction PolicyActor(std::shared_ptr<const Policy> policy) {
  if (!policy->recurrent()) return [policy](const Eigen::VectorXf& x) { return policy->Act(x); };
  return [policy, state = Eigen::VectorXf(Eigen::VectorXf::Zero(policy->memory.hidden()))](
             const Eigen::VectorXf& x) mutable { return policy->Act(x, &state); };
}

}  // namespace

PolicyPilot::PolicyPilot(std::shared_ptr<const Policy> policy, const engine::Scenario& scenario, std::string name)
    : PolicyPilot(PolicyActor(policy), policy->observation, policy->base, scenario, std::move(name)) {}

PolicyPilot::PolicyPilot(ActorFunction actor, ObservationKind resolved, const BaseSpec& base,
                         const engine::Scenario& scenario, std::string name)
    : actor_(std::move(actor)), handoff_(scenario), input_(resolved, base, scenario), name_(std::move(name)) {}

engine::PilotAction PolicyPilot::Act(const engine::Observation& o) {
  if (handoff_.Engaged(o)) return handoff_.Act(o);
  const Eigen::Vector2f out = actor_(input_.Observe(o));
  const Eigen::Vector2d a = input_.Command(out.cast<double>());
  engine::PilotAction act;
  act.roll = a.x();
  act.pitch = a.y();
  act.climb_rate = handoff_.ClimbRate();
  return act;
}

}  // namespace alight::learning
