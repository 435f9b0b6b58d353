// Calibration config reader.
#include "calibration/config_file.h"

#include <cmath>
#include <numbers>

#include "common/input_error.h"
#include "common/yaml_reader.h"

namespace alight::calibration {
namespace {

template <size_t N>
void Names(common::YamlReader& r, const YAML::Node& n, const std::string& path, std::array<std::string, N>* out) {
  if (!n.IsSequence() || n.size() != N)
    r.Fail(n, path, common::Describe(n), "must be a list of " + std::to_string(N) + " column names");
  for (size_t i = 0; i < N; ++i) (*out)[i] = r.String(n[i], path + "[" + std::to_string(i) + "]");
}

void NameList(common::YamlReader& r, const YAML::Node& n, const std::string& path, std::vector<std::string>* out) {
  if (!n.IsSequence() || n.size() == 0)
    r.Fail(n, path, common::Describe(n), "must be a list of column names, one per motor");
  for (size_t i = 0; i < n.size(); ++i) out->push_back(r.String(n[i], path + "[" + std::to_string(i) + "]"));
}

bool Bool(common::YamlReader& r, const YAML::Node& n, const std::string& path) {
  const std::string s = r.String(n, path);
  if (s == "true") return true;
  if (s == "false") return false;
  r.Fail(n, path, s, "must be true or false");
}

void ReadColumns(common::YamlReader& r, const YAML::Node& n, logs::ColumnMap* m) {
  r.RequireMap(
      n, "log.columns",
      {"t", "position", "velocity", "quaternion", "euler", "rates", "acc", "rpm", "command", "battery_v", "armed"});
  *m = logs::ColumnMap{};
  m->defaults = false;
  m->position = {};
  m->velocity = {};
  m->quaternion = {};
  m->rates = {};
  m->acc = {};
  m->t = r.String(r.Required(n, "log.columns", "t"), "log.columns.t");
  if (n["position"]) Names(r, n["position"], "log.columns.position", &m->position);
  if (n["velocity"]) Names(r, n["velocity"], "log.columns.velocity", &m->velocity);
  if (n["quaternion"]) Names(r, n["quaternion"], "log.columns.quaternion", &m->quaternion);
  if (n["euler"]) Names(r, n["euler"], "log.columns.euler", &m->euler);
  if (n["rates"]) Names(r, n["rates"], "log.columns.rates", &m->rates);
  if (n["acc"]) Names(r, n["acc"], "log.columns.acc", &m->acc);
  if (n["rpm"]) NameList(r, n["rpm"], "log.columns.rpm", &m->rpm);
  if (n["command"]) NameList(r, n["command"], "log.columns.command", &m->command);
  if (n["battery_v"]) m->battery_v = r.String(n["battery_v"], "log.columns.battery_v");
  if (n["armed"]) m->armed = r.String(n["armed"], "log.columns.armed");
  if (m->quaternion[0].empty() && m->euler[0].empty())
    r.Fail(n, "log.columns.quaternion", "missing", "is required (or log.columns.euler)");
  if (m->rates[0].empty()) r.Fail(n, "log.columns.rates", "missing", "is required");
  if (m->rpm.empty() && m->command.empty())
    r.Fail(n, "log.columns.rpm", "missing", "is required (or log.columns.command)");
}

void ReadLog(common::YamlReader& r, const YAML::Node& n, logs::LogConfig* log) {
  r.RequireMap(n, "log", {"format", "uav", "columns", "units", "frame", "command", "rotor_order"});
  std::string format = "alight";
  if (n["format"]) format = r.String(n["format"], "log.format");
  if (format != "alight" && format != "columns") r.Fail(n["format"], "log.format", format, "must be alight or columns");
  if (format == "columns" && !n["columns"]) r.Fail(n, "log.columns", "missing", "is required with format: columns");
  if (format == "alight" && n["columns"]) r.Fail(n["columns"], "log.columns", "a map", "needs format: columns");
  if (n["columns"]) ReadColumns(r, n["columns"], &log->columns);
  log->command.issued_previous_row = format == "alight";
  if (n["uav"]) log->uav = r.Integer(n["uav"], "log.uav");
  if (const YAML::Node u = n["units"]) {
    r.RequireMap(u, "log.units", {"time", "angles", "rotor_speed"});
    if (u["time"]) {
      const std::string s = r.String(u["time"], "log.units.time");
      if (s == "s")
        log->units.time_scale = 1.0;
      else if (s == "ms")
        log->units.time_scale = 1e-3;
      else if (s == "us")
        log->units.time_scale = 1e-6;
      else
        r.Fail(u["time"], "log.units.time", s, "must be s, ms or us");
    }
    if (u["angles"]) {
      const std::string s = r.String(u["angles"], "log.units.angles");
      if (s == "rad")
        log->units.angle_scale = 1.0;
      else if (s == "deg")
        log->units.angle_scale = std::numbers::pi / 180.0;
      else
        r.Fail(u["angles"], "log.units.angles", s, "must be rad or deg");
    }
    if (u["rotor_speed"]) {
      const std::string s = r.String(u["rotor_speed"], "log.units.rotor_speed");
      if (s == "rpm")
        log->units.rpm_scale = 1.0;
      else if (s == "rad/s")
        log->units.rpm_scale = 60.0 / (2.0 * std::numbers::pi);
      else if (s == "hz")
        log->units.rpm_scale = 60.0;
      else
        r.Fail(u["rotor_speed"], "log.units.rotor_speed", s, "must be rpm, rad/s or hz");
    }
  }
  if (n["frame"]) {
    const std::string s = r.String(n["frame"], "log.frame");
    const auto frame = common::FromName(logs::kLogFrameNames, s);
    if (!frame) r.Fail(n["frame"], "log.frame", s, "must be " + common::AllowedNames(logs::kLogFrameNames));
    log->units.frame = *frame;
  }
  if (const YAML::Node cmd = n["command"]) {
    r.RequireMap(cmd, "log.command", {"kind", "map", "pwm_range", "issued_previous_row"});
    if (cmd["kind"]) {
      const std::string s = r.String(cmd["kind"], "log.command.kind");
      const auto kind = common::FromName(logs::kCommandKindNames, s);
      if (!kind) r.Fail(cmd["kind"], "log.command.kind", s, "must be " + common::AllowedNames(logs::kCommandKindNames));
      log->command.kind = *kind;
    }
    if (const YAML::Node m = cmd["map"]) {
      if (!m.IsSequence() || m.size() < 2 || m.size() > 3)
        r.Fail(m, "log.command.map", common::Describe(m),
               "must be [a0, a1] or [a0, a1, a2] (rpm = a0 + a1 u + a2 u^2)");
      log->command.coefficients = {0.0, 0.0, 0.0};
      for (size_t i = 0; i < m.size(); ++i)
        log->command.coefficients[i] = r.Number(m[i], "log.command.map[" + std::to_string(i) + "]");
    }
    if (const YAML::Node p = cmd["pwm_range"]) {
      if (!p.IsSequence() || p.size() != 2)
        r.Fail(p, "log.command.pwm_range", common::Describe(p),
               "must be [min, max] in us (PWM_MAIN_MIN, PWM_MAIN_MAX)");
      log->command.pwm_range = {r.Number(p[0], "log.command.pwm_range[0]"), r.Number(p[1], "log.command.pwm_range[1]")};
    }
    if (cmd["issued_previous_row"])
      log->command.issued_previous_row = Bool(r, cmd["issued_previous_row"], "log.command.issued_previous_row");
  }
  if (const YAML::Node o = n["rotor_order"]) {
    if (!o.IsSequence()) r.Fail(o, "log.rotor_order", common::Describe(o), "must be a list of rotor numbers");
    for (size_t i = 0; i < o.size(); ++i)
      log->rotor_order.push_back(r.Integer(o[i], "log.rotor_order[" + std::to_string(i) + "]"));
  }
}

void ReadParameters(common::YamlReader& r, const YAML::Node& n, std::array<ParameterSpec, kParameterCount>* specs) {
  const auto& names = ParameterNames();
  if (!n.IsMap()) r.Fail(n, "parameters", common::Describe(n), "must be a map of parameter names");
  for (const auto& kv : n) {
    const std::string key = kv.first.Scalar();
    int id = -1;
    for (int i = 0; i < kParameterCount; ++i)
      if (key == names[i]) id = i;
    if (id < 0) {
      std::string list;
      for (const char* a : names) list += (list.empty() ? "" : ", ") + std::string(a);
      r.Fail(kv.first, "parameters." + key, common::Describe(kv.second),
             "is not a known parameter (known: " + list + ")");
    }
    const std::string path = "parameters." + key;
    ParameterSpec& s = (*specs)[id];
    const YAML::Node v = kv.second;
    if (v.IsScalar()) {  // shorthand: `k_thrust: true` / `mass: false`
      s.fit = Bool(r, v, path);
      continue;
    }
    r.RequireMap(v, path, {"fit", "initial", "lower", "upper"});
    if (v["fit"]) s.fit = Bool(r, v["fit"], path + ".fit");
    if (v["initial"]) s.initial = r.Number(v["initial"], path + ".initial");
    if (v["lower"]) s.lower = r.Number(v["lower"], path + ".lower");
    if (v["upper"]) s.upper = r.Number(v["upper"], path + ".upper");
  }
}

}  // namespace

CalibrationConfig ParseCalibrationConfig(const std::string& text, const std::string& source) {
  common::YamlReader r(source);
  const YAML::Node doc = r.Parse(text);
  CalibrationConfig cfg = DefaultCalibrationConfig();
  if (doc.IsNull()) return cfg;  // an empty file: all defaults
  r.RequireMap(doc, "",
               {"log", "parameters", "weights", "loss", "segments", "derivative_half_span", "motor_window", "solver",
                "identifiability", "uncertainty", "report"});
  if (doc["log"]) ReadLog(r, doc["log"], &cfg.log);
  if (doc["parameters"]) ReadParameters(r, doc["parameters"], &cfg.parameters);
  if (const YAML::Node w = doc["weights"]) {
    r.RequireMap(w, "weights", {"specific_force", "angular_acceleration", "rpm"});
    r.OptionalNumber(w, "weights", "specific_force", &cfg.sigma_specific_force);
    r.OptionalNumber(w, "weights", "angular_acceleration", &cfg.sigma_angular_acceleration);
    r.OptionalNumber(w, "weights", "rpm", &cfg.sigma_rpm);
  }
  if (const YAML::Node l = doc["loss"]) {
    r.RequireMap(l, "loss", {"type", "scale"});
    if (l["type"]) {
      const std::string s = r.String(l["type"], "loss.type");
      const auto kind = common::FromName(kRobustLossNames, s);
      if (!kind) r.Fail(l["type"], "loss.type", s, "must be " + common::AllowedNames(kRobustLossNames));
      cfg.loss.kind = *kind;
    }
    r.OptionalNumber(l, "loss", "scale", &cfg.loss.scale);
  }
  if (const YAML::Node s = doc["segments"]) {
    r.RequireMap(s, "segments", {"time_range", "min_thrust_to_weight", "saturation_margin"});
    if (const YAML::Node t = s["time_range"]) {
      if (!t.IsSequence() || t.size() != 2)
        r.Fail(t, "segments.time_range", common::Describe(t), "must be [start, end] in s");
      cfg.time_range =
          std::array<double, 2>{r.Number(t[0], "segments.time_range[0]"), r.Number(t[1], "segments.time_range[1]")};
    }
    r.OptionalNumber(s, "segments", "min_thrust_to_weight", &cfg.min_thrust_to_weight);
    r.OptionalNumber(s, "segments", "saturation_margin", &cfg.saturation_margin);
  }
  r.OptionalNumber(doc, "", "derivative_half_span", &cfg.derivative_half_span);
  r.OptionalNumber(doc, "", "motor_window", &cfg.motor_window);
  if (const YAML::Node s = doc["solver"]) {
    r.RequireMap(s, "solver", {"max_iterations", "threads"});
    if (s["max_iterations"]) cfg.max_iterations = r.Integer(s["max_iterations"], "solver.max_iterations");
    if (s["threads"]) cfg.threads = r.Integer(s["threads"], "solver.threads");
  }
  if (const YAML::Node i = doc["identifiability"]) {
    r.RequireMap(i, "identifiability", {"max_relative_std"});
    r.OptionalNumber(i, "identifiability", "max_relative_std", &cfg.max_relative_std);
  }
  if (const YAML::Node u = doc["uncertainty"]) {
    r.RequireMap(u, "uncertainty", {"window", "compare_halves", "model_error_sigmas"});
    r.OptionalNumber(u, "uncertainty", "window", &cfg.uncertainty_window);
    if (u["compare_halves"]) cfg.compare_halves = Bool(r, u["compare_halves"], "uncertainty.compare_halves");
    r.OptionalNumber(u, "uncertainty", "model_error_sigmas", &cfg.model_error_sigmas);
  }
  if (const YAML::Node p = doc["report"]) {
    r.RequireMap(p, "report", {"plots"});
    if (p["plots"]) cfg.plots = Bool(r, p["plots"], "report.plots");
  }
  if (auto e = Validate(cfg)) r.FailAt(e->field, e->value, e->rule);
  return cfg;
}

CalibrationConfig LoadCalibrationConfig(const std::string& path) {
  std::string text, why;
  if (!common::ReadYamlFile(path, &text, &why))
    throw common::InputError(path + ": cannot read the calibration config (it " + why + ")");
  return ParseCalibrationConfig(text, path);
}

}  // namespace alight::calibration
