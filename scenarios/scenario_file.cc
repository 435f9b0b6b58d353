// Scenario file parser: YAML -> engine::Scenario, with range checks that name file, line and key.
#include "scenarios/scenario_file.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <system_error>

#include "common/csv.h"
#include "common/input_error.h"
#include "scenarios/vehicle_file.h"

namespace alight::scenarios {
namespace {

namespace fs = std::filesystem;
using engine::Scenario;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Join(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

// Typed reads with range rules over a common::YamlReader.
class Fields {
 public:
  explicit Fields(common::YamlReader* r) : r_(r) {}
  common::YamlReader& r() { return *r_; }

  /// Reads map[key] into *v if present; checks lo <= v <= hi (or strict when open).
  void Num(const YAML::Node& map, const std::string& prefix, const std::string& key, double* v, double lo = -kInf,
           double hi = kInf, bool lo_open = false) {
    const YAML::Node n = map[key];
    if (!n) return;
    const std::string path = Join(prefix, key);
    *v = r_->Number(n, path);
    CheckRange(n, path, *v, lo, hi, lo_open);
  }
  void Int(const YAML::Node& map, const std::string& prefix, const std::string& key, int* v, int lo, int hi) {
    const YAML::Node n = map[key];
    if (!n) return;
    const std::string path = Join(prefix, key);
    *v = r_->Integer(n, path);
    if (*v < lo || *v > hi)
      r_->Fail(n, path, n.Scalar(), "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  void Bool(const YAML::Node& map, const std::string& prefix, const std::string& key, bool* v) {
    const YAML::Node n = map[key];
    if (!n) return;
    const std::string s = r_->String(n, Join(prefix, key));
    if (s == "true") *v = true;
    else if (s == "false") *v = false;
    else r_->Fail(n, Join(prefix, key), s, "must be true or false");
  }
  template <int N>
  void Vec(const YAML::Node& map, const std::string& prefix, const std::string& key, Eigen::Matrix<double, N, 1>* v,
           double lo = -kInf, double hi = kInf) {
    const YAML::Node n = map[key];
    if (!n) return;
    const std::string path = Join(prefix, key);
    if (!n.IsSequence() || n.size() != N)
      r_->Fail(n, path, common::Describe(n), "must be a list of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      (*v)[i] = r_->Number(n[i], p);
      CheckRange(n[i], p, (*v)[i], lo, hi, false);
    }
  }
  /// A [low, high] pair with low <= high inside [lo, hi].
  void Range2(const YAML::Node& map, const std::string& prefix, const std::string& key, double* a, double* b,
              double lo, double hi) {
    Eigen::Vector2d v(*a, *b);
    Vec<2>(map, prefix, key, &v, lo, hi);
    if (v[0] > v[1]) r_->Fail(map[key], Join(prefix, key), common::Describe(map[key]), "needs low <= high");
    *a = v[0];
    *b = v[1];
  }
  std::string Enum(const YAML::Node& map, const std::string& prefix, const std::string& key,
                   std::initializer_list<const char*> allowed, const std::string& fallback) {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    const std::string s = r_->String(n, Join(prefix, key));
    std::string list;
    for (const char* a : allowed) {
      if (s == a) return s;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    r_->Fail(n, Join(prefix, key), s, "must be one of " + list);
  }
  /// Fails unless lo <= v <= hi (lo < v when lo_open).
  void CheckRange(const YAML::Node& n, const std::string& path, double v, double lo, double hi, bool lo_open) {
    const bool bad_lo = lo_open ? !(v > lo) : !(v >= lo);
    if (bad_lo || v > hi) {
      std::string rule;
      if (hi == kInf) rule = std::string("must be ") + (lo_open ? "> " : ">= ") + common::FormatValue(lo);
      else if (lo == -kInf) rule = "must be <= " + common::FormatValue(hi);
      else rule = std::string("must be in ") + (lo_open ? "(" : "[") + common::FormatValue(lo) + ", " + common::FormatValue(hi) + "]";
      r_->Fail(n, path, n.IsScalar() ? n.Scalar() : common::Describe(n), rule);
    }
  }

 private:
  common::YamlReader* r_;
};

// Vehicle models already compiled for this scenario, by file: 64 UAVs of one type load it once.
using ModelCache = std::map<std::string, std::shared_ptr<const vehicles::MulticopterModel>>;

void ParseUav(Fields& f, const YAML::Node& n, const std::string& path, const fs::path& base, ModelCache* models,
              engine::UavSpec* u) {
  f.r().RequireMap(n, path, {"vehicle", "position", "velocity", "yaw_deg", "external_force", "start_time", "drag"});
  const YAML::Node v = f.r().Required(n, path, "vehicle");
  u->vehicle = f.r().String(v, Join(path, "vehicle"));
  const fs::path beside = base / u->vehicle;
  std::error_code ec;  // a name the OS rejects (too long, say) is no file
  const std::string file = fs::is_regular_file(beside, ec) ? beside.string() : ResolveVehiclePath(u->vehicle);
  if (!fs::is_regular_file(file, ec))
    f.r().Fail(v, Join(path, "vehicle"), u->vehicle, "is neither a vehicle file nor a shipped vehicle (paper-quad, t810-hexa)");
  auto& model = (*models)[file];
  if (!model) model = LoadVehicleModel(file);
  u->model = model;
  if (n["drag"]) {
    // The scenario's drag replaces the vehicle file's (so wind acts, and drag can be randomised).
    vehicles::MulticopterParams p = u->model->params;
    f.Vec<3>(n, path, "drag", &p.drag_linear, 0.0, 100.0);
    if (auto e = vehicles::Validate(p)) f.r().FailAt(Join(path, e->field), e->value, e->rule);
    u->model = std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(p));
  }
  f.Vec<3>(n, path, "position", &u->position, -1e4, 1e4);
  if (u->position.z() <= 0.0)
    f.r().Fail(n["position"], Join(path, "position[2]"), common::FormatValue(u->position.z()), "must be > 0 (height above the pad)");
  f.Vec<3>(n, path, "velocity", &u->velocity, -50, 50);
  f.Num(n, path, "yaw_deg", &u->yaw_deg, -360, 360);
  f.Vec<3>(n, path, "external_force", &u->external_force, -1e3, 1e3);
  f.Num(n, path, "start_time", &u->start_time, 0, 1e5);
}

void ParsePad(Fields& f, const YAML::Node& n, const std::string& path, engine::PadSpec* p) {
  f.r().RequireMap(n, path, {"size", "offset", "marker"});
  f.Num(n, path, "size", &p->size, 0.05, 50, true);
  f.Vec<2>(n, path, "offset", &p->offset, -50, 50);
  p->marker_size = 0.8 * p->size;
  if (const YAML::Node m = n["marker"]) {
    const std::string mp = Join(path, "marker");
    f.r().RequireMap(m, mp, {"dictionary", "id", "size"});
    p->dictionary = f.Enum(m, mp, "dictionary",
                           {"DICT_4X4_50", "DICT_4X4_100", "DICT_4X4_250", "DICT_5X5_50", "DICT_5X5_100", "DICT_6X6_50",
                            "DICT_6X6_250", "DICT_7X7_50", "DICT_ARUCO_ORIGINAL"},
                           p->dictionary);
    const int max_id = p->dictionary.find("_50") != std::string::npos ? 49 : p->dictionary.find("_100") != std::string::npos ? 99
                     : p->dictionary.find("_250") != std::string::npos ? 249 : 1023;
    f.Int(m, mp, "id", &p->marker_id, 0, max_id);
    f.Num(m, mp, "size", &p->marker_size, 0.01, p->size);
  }
}

void ParsePath(Fields& f, const YAML::Node& n, const std::string& path, vehicles::PathParams* p) {
  f.r().RequireMap(n, path, {"type", "start", "heading_deg", "radius", "waypoints", "spline"});
  const std::string type = f.Enum(n, path, "type", {"straight", "arc", "polyline"}, "straight");
  p->kind = type == "arc" ? vehicles::PathParams::Kind::kArc
          : type == "polyline" ? vehicles::PathParams::Kind::kPolyline : vehicles::PathParams::Kind::kStraight;
  f.Vec<2>(n, path, "start", &p->start, -1e5, 1e5);
  f.Num(n, path, "heading_deg", &p->heading_deg, -360, 360);
  f.Num(n, path, "radius", &p->radius, -1e5, 1e5);
  if (p->kind == vehicles::PathParams::Kind::kArc && std::abs(p->radius) < 5.0)
    f.r().Fail(n["radius"] ? n["radius"] : n, Join(path, "radius"), common::FormatValue(p->radius), "must be at least 5 m in magnitude");
  f.Bool(n, path, "spline", &p->spline);
  if (const YAML::Node w = n["waypoints"]) {
    const std::string wp = Join(path, "waypoints");
    if (!w.IsSequence()) f.r().Fail(w, wp, common::Describe(w), "must be a list of [x, y] points");
    p->waypoints.clear();
    for (size_t i = 0; i < w.size(); ++i) {
      const std::string ip = wp + "[" + std::to_string(i) + "]";
      if (!w[i].IsSequence() || w[i].size() != 2) f.r().Fail(w[i], ip, common::Describe(w[i]), "must be [x, y]");
      Eigen::Vector2d q;
      for (int k = 0; k < 2; ++k) {
        const std::string kp = ip + "[" + std::to_string(k) + "]";
        q[k] = f.r().Number(w[i][k], kp);
        f.CheckRange(w[i][k], kp, q[k], -1e5, 1e5, false);
      }
      p->waypoints.push_back(q);
      if (i > 0 && (p->waypoints[i] - p->waypoints[i - 1]).norm() < 0.1)
        f.r().Fail(w[i], ip, common::Describe(w[i]), "must be at least 0.1 m from the previous waypoint");
    }
  }
  if (p->kind == vehicles::PathParams::Kind::kPolyline && p->waypoints.size() < 2)
    f.r().Fail(n, Join(path, "waypoints"), std::to_string(p->waypoints.size()) + " points", "a polyline needs at least 2");
}

void ParseTruck(Fields& f, const YAML::Node& n, const std::string& path, vehicles::TruckParams* t) {
  f.r().RequireMap(n, path, {"path", "speed", "vibration", "deck_height"});
  if (const YAML::Node p = n["path"]) ParsePath(f, p, Join(path, "path"), &t->path);
  f.Num(n, path, "deck_height", &t->deck_height, 0.0, 10.0);
  if (const YAML::Node s = n["speed"]) {
    const std::string sp = Join(path, "speed");
    f.r().RequireMap(s, sp, {"profile", "speed", "target_speed", "accel", "start_time", "drive_time", "stop_time"});
    const std::string k = f.Enum(s, sp, "profile", {"constant", "accelerate", "brake", "stop_and_go"}, "constant");
    using K = vehicles::SpeedProfileParams::Kind;
    t->speed.kind = k == "accelerate" ? K::kAccelerate : k == "brake" ? K::kBrake : k == "stop_and_go" ? K::kStopAndGo : K::kConstant;
    f.Num(s, sp, "speed", &t->speed.speed, 0, 60);
    f.Num(s, sp, "target_speed", &t->speed.target_speed, 0, 60);
    f.Num(s, sp, "accel", &t->speed.accel, 0, 20, true);
    f.Num(s, sp, "start_time", &t->speed.start_time, 0, 1e5);
    f.Num(s, sp, "drive_time", &t->speed.drive_time, 0, 1e5, true);
    f.Num(s, sp, "stop_time", &t->speed.stop_time, 0, 1e5);
  }
  if (const YAML::Node v = n["vibration"]) {
    const std::string vp = Join(path, "vibration");
    f.r().RequireMap(v, vp, {"heave", "roll_deg", "pitch_deg", "frequency", "components", "reference_speed"});
    f.Num(v, vp, "heave", &t->vibration.heave_amplitude, 0, 0.5);
    f.Num(v, vp, "roll_deg", &t->vibration.roll_amplitude_deg, 0, 10);
    f.Num(v, vp, "pitch_deg", &t->vibration.pitch_amplitude_deg, 0, 10);
    f.Range2(v, vp, "frequency", &t->vibration.frequency_min, &t->vibration.frequency_max, 0.1, 50);
    f.Int(v, vp, "components", &t->vibration.components, 1, 32);
    f.Num(v, vp, "reference_speed", &t->vibration.reference_speed, 0, 60, true);
  }
}

// WMO sea state codes: middle of the code's significant height range and its modal period.
bool SeaStateCode(int code, double* hs, double* tp) {
  static const double kHs[] = {0.0, 0.05, 0.3, 0.88, 1.88, 3.25, 5.0, 7.5};
  static const double kTp[] = {0.0, 2.0, 4.8, 7.5, 8.8, 9.7, 12.4, 15.0};
  if (code < 1 || code > 7) return false;
  *hs = kHs[code];
  *tp = kTp[code];
  return true;
}

void ParseBoat(Fields& f, const YAML::Node& n, const std::string& path, vehicles::BoatParams* b) {
  f.r().RequireMap(n, path, {"start", "heading_deg", "speed", "sea", "deck_height", "length", "beam", "roll_gain", "pitch_gain"});
  f.Vec<2>(n, path, "start", &b->start, -1e5, 1e5);
  f.Num(n, path, "heading_deg", &b->heading_deg, -360, 360);
  f.Num(n, path, "speed", &b->speed, 0, 30);
  f.Num(n, path, "deck_height", &b->deck_height, 0, 30);
  f.Num(n, path, "length", &b->length, 1, 400);
  f.Num(n, path, "beam", &b->beam, 1, 100);
  f.Num(n, path, "roll_gain", &b->roll_gain, 0, 5);
  f.Num(n, path, "pitch_gain", &b->pitch_gain, 0, 5);
  if (const YAML::Node s = n["sea"]) {
    const std::string sp = Join(path, "sea");
    f.r().RequireMap(s, sp, {"state", "significant_wave_height", "peak_period", "gamma", "direction_deg", "components"});
    if (const YAML::Node code = s["state"]) {
      const int c = f.r().Integer(code, Join(sp, "state"));
      if (!SeaStateCode(c, &b->sea.significant_wave_height, &b->sea.peak_period))
        f.r().Fail(code, Join(sp, "state"), code.Scalar(), "must be a WMO sea state code in [1, 7]");
    }
    f.Num(s, sp, "significant_wave_height", &b->sea.significant_wave_height, 0, 15);
    f.Num(s, sp, "peak_period", &b->sea.peak_period, 1, 25);
    f.Num(s, sp, "gamma", &b->sea.gamma, 1, 7);
    f.Num(s, sp, "direction_deg", &b->sea.direction_deg, -360, 360);
    f.Int(s, sp, "components", &b->sea.components, 1, 256);
  }
}

void ParseCarrier(Fields& f, const YAML::Node& n, engine::CarrierSpec* c) {
  const std::string path = "carrier";
  f.r().RequireMap(n, path, {"type", "deck", "pad", "position", "yaw_deg", "velocity", "truck", "boat"});
  const std::string type = f.Enum(n, path, "type", {"pad", "moving_pad", "truck", "boat"}, "");
  if (type.empty()) f.r().Fail(n, "carrier.type", "missing", "is required (pad, moving_pad, truck or boat)");
  c->kind = type == "truck" ? engine::CarrierSpec::Kind::kTruck : type == "boat" ? engine::CarrierSpec::Kind::kBoat
                                                                               : engine::CarrierSpec::Kind::kPad;
  auto only_for = [&](const char* key, bool allowed) {
    if (n[key] && !allowed) f.r().Fail(n[key], Join(path, key), common::Describe(n[key]), "is not used by carrier type " + type);
  };
  only_for("velocity", type == "moving_pad");
  only_for("position", type == "pad" || type == "moving_pad");
  only_for("yaw_deg", type == "pad" || type == "moving_pad");
  only_for("truck", type == "truck");
  only_for("boat", type == "boat");
  // Decks: a pad lies on the ground; trucks and boats carry theirs.
  c->deck_size = type == "truck" ? Eigen::Vector2d(6.0, 2.4) : type == "boat" ? Eigen::Vector2d(8.0, 6.0) : Eigen::Vector2d(2.0, 2.0);
  c->deck_thickness = type == "truck" ? 0.1 : type == "boat" ? 0.2 : 0.02;
  if (const YAML::Node d = n["deck"]) {
    f.r().RequireMap(d, "carrier.deck", {"size", "thickness"});
    f.Vec<2>(d, "carrier.deck", "size", &c->deck_size, 0.2, 500);
    f.Num(d, "carrier.deck", "thickness", &c->deck_thickness, 0.01, 5, true);
  }
  c->pad.size = std::min(1.0, std::min(c->deck_size[0], c->deck_size[1]));
  c->pad.marker_size = 0.8 * c->pad.size;
  if (const YAML::Node p = n["pad"]) ParsePad(f, p, "carrier.pad", &c->pad);
  if (std::abs(c->pad.offset[0]) + c->pad.size / 2 > c->deck_size[0] / 2 + 1e-9 ||
      std::abs(c->pad.offset[1]) + c->pad.size / 2 > c->deck_size[1] / 2 + 1e-9)
    f.r().FailAt("carrier.pad", "size " + common::FormatValue(c->pad.size), "must fit on the deck (" +
                 common::FormatValue(c->deck_size[0]) + " x " + common::FormatValue(c->deck_size[1]) + " m)");
  f.Vec<3>(n, path, "position", &c->pad_motion.position, -1e5, 1e5);
  f.Num(n, path, "yaw_deg", &c->pad_motion.yaw_deg, -360, 360);
  f.Vec<2>(n, path, "velocity", &c->pad_motion.velocity, -30, 30);
  if (const YAML::Node t = n["truck"]) ParseTruck(f, t, "carrier.truck", &c->truck);
  if (const YAML::Node b = n["boat"]) ParseBoat(f, b, "carrier.boat", &c->boat);
  // The carrier models' own rules, for what the ranges above cannot see (accelerate needs
  // target_speed >= speed, say): an common::InputError here rather than std::invalid_argument in Episode.
  std::optional<common::FieldError> e;
  std::string at = path;
  switch (c->kind) {
    case engine::CarrierSpec::Kind::kTruck: e = vehicles::Validate(c->truck), at = "carrier.truck"; break;
    case engine::CarrierSpec::Kind::kBoat: e = vehicles::Validate(c->boat), at = "carrier.boat"; break;
    case engine::CarrierSpec::Kind::kPad: e = vehicles::Validate(c->pad_motion); break;
  }
  if (e) f.r().FailAt(Join(at, e->field), e->value, e->rule);
}

void ParseWind(Fields& f, const YAML::Node& n, engine::WindParams* w) {
  f.r().RequireMap(n, "wind", {"mean", "turbulence", "gusts", "random_gusts"});
  if (const YAML::Node m = n["mean"]) {
    f.r().RequireMap(m, "wind.mean", {"speed", "direction_deg", "profile", "reference_height", "exponent", "roughness_length"});
    f.Num(m, "wind.mean", "speed", &w->mean.speed, 0, 40);
    f.Num(m, "wind.mean", "direction_deg", &w->mean.direction_deg, -360, 360);
    const std::string p = f.Enum(m, "wind.mean", "profile", {"uniform", "power_law", "log"}, "uniform");
    using P = engine::MeanWindParams::Profile;
    w->mean.profile = p == "power_law" ? P::kPowerLaw : p == "log" ? P::kLogarithmic : P::kUniform;
    f.Num(m, "wind.mean", "reference_height", &w->mean.reference_height, 0.5, 300);
    f.Num(m, "wind.mean", "exponent", &w->mean.power_exponent, 0, 1);
    f.Num(m, "wind.mean", "roughness_length", &w->mean.roughness_length, 1e-4, 2, true);
    if (w->mean.profile == P::kLogarithmic && w->mean.roughness_length >= w->mean.reference_height)
      f.r().FailAt("wind.mean.roughness_length", common::FormatValue(w->mean.roughness_length), "must be below reference_height");
  }
  if (const YAML::Node t = n["turbulence"]) {
    f.r().RequireMap(t, "wind.turbulence", {"severity", "w20", "airspeed_floor"});
    const std::string s = f.Enum(t, "wind.turbulence", "severity", {"none", "light", "moderate", "severe", "custom"}, "none");
    using S = engine::TurbulenceSeverity;
    w->turbulence.severity = s == "light" ? S::kLight : s == "moderate" ? S::kModerate : s == "severe" ? S::kSevere
                           : s == "custom" ? S::kCustom : S::kNone;
    f.Num(t, "wind.turbulence", "w20", &w->turbulence.w20, 0, 40);
    if (t["w20"] && w->turbulence.severity != S::kCustom)
      f.r().Fail(t["w20"], "wind.turbulence.w20", t["w20"].Scalar(), "needs severity: custom");
    if (w->turbulence.severity == S::kCustom && !t["w20"])
      f.r().Fail(t, "wind.turbulence.w20", "missing", "is required with severity: custom");
    f.Num(t, "wind.turbulence", "airspeed_floor", &w->turbulence.airspeed_floor, 0.1, 20);
  }
  if (const YAML::Node g = n["gusts"]) {
    if (!g.IsSequence()) f.r().Fail(g, "wind.gusts", common::Describe(g), "must be a list of {start, duration, amplitude}");
    for (size_t i = 0; i < g.size(); ++i) {
      const std::string gp = "wind.gusts[" + std::to_string(i) + "]";
      f.r().RequireMap(g[i], gp, {"start", "duration", "amplitude"});
      engine::GustParams gust;
      f.r().Required(g[i], gp, "start");
      f.r().Required(g[i], gp, "duration");
      f.r().Required(g[i], gp, "amplitude");
      f.Num(g[i], gp, "start", &gust.start, 0, 1e5);
      f.Num(g[i], gp, "duration", &gust.duration, 0.05, 100, true);
      f.Vec<3>(g[i], gp, "amplitude", &gust.amplitude_W, -40, 40);
      w->gusts.push_back(gust);
    }
  }
  if (const YAML::Node r = n["random_gusts"]) {
    const std::string rp = "wind.random_gusts";
    f.r().RequireMap(r, rp, {"rate", "amplitude", "duration", "vertical_fraction"});
    f.Num(r, rp, "rate", &w->random_gusts.rate, 0, 10);
    f.Range2(r, rp, "amplitude", &w->random_gusts.amplitude_min, &w->random_gusts.amplitude_max, 0, 40);
    f.Range2(r, rp, "duration", &w->random_gusts.duration_min, &w->random_gusts.duration_max, 0.05, 100);
    f.Num(r, rp, "vertical_fraction", &w->random_gusts.vertical_fraction, 0, 1);
  }
}

void ParseCamera(Fields& f, const YAML::Node& n, engine::CameraSpec* c) {
  const std::string cp = "camera";
  f.r().RequireMap(n, cp, {"resolution", "fov_deg", "intrinsics", "distortion", "rate", "latency", "pixel_noise", "dropout", "offset"});
  Eigen::Vector2d res(c->width, c->height);
  f.Vec<2>(n, cp, "resolution", &res, 16, 8192);
  c->width = static_cast<int>(res[0]);
  c->height = static_cast<int>(res[1]);
  if (res[0] != c->width || res[1] != c->height) f.r().FailAt("camera.resolution", common::Describe(n["resolution"]), "must be whole pixels");
  if (n["fov_deg"] && n["intrinsics"]) f.r().Fail(n["intrinsics"], "camera.intrinsics", "a map", "conflicts with fov_deg: give one");
  double fov = 78.0;  // the paper's Logitech C920: 78 deg diagonal; used here as the horizontal field
  f.Num(n, cp, "fov_deg", &fov, 10, 170);
  c->fx = c->fy = (c->width / 2.0) / std::tan(fov * std::numbers::pi / 360.0);
  c->cx = (c->width - 1) / 2.0;
  c->cy = (c->height - 1) / 2.0;
  if (const YAML::Node k = n["intrinsics"]) {
    f.r().RequireMap(k, "camera.intrinsics", {"fx", "fy", "cx", "cy"});
    for (const char* key : {"fx", "fy", "cx", "cy"}) f.r().Required(k, "camera.intrinsics", key);
    f.Num(k, "camera.intrinsics", "fx", &c->fx, 1, 1e5, true);
    f.Num(k, "camera.intrinsics", "fy", &c->fy, 1, 1e5, true);
    f.Num(k, "camera.intrinsics", "cx", &c->cx, 0, c->width);
    f.Num(k, "camera.intrinsics", "cy", &c->cy, 0, c->height);
  }
  if (const YAML::Node d = n["distortion"]) {
    if (!d.IsSequence() || d.size() != 5) f.r().Fail(d, "camera.distortion", common::Describe(d), "must be [k1, k2, p1, p2, k3]");
    for (int i = 0; i < 5; ++i) {
      const std::string p = "camera.distortion[" + std::to_string(i) + "]";
      c->distortion[i] = f.r().Number(d[i], p);
      if (std::abs(c->distortion[i]) > 2.0) f.r().Fail(d[i], p, d[i].Scalar(), "must be in [-2, 2]");
    }
  }
  f.Num(n, cp, "rate", &c->rate, 1, 1000);
  f.Num(n, cp, "latency", &c->latency, 0, 2);
  f.Num(n, cp, "pixel_noise", &c->pixel_noise, 0, 100);
  f.Num(n, cp, "dropout", &c->dropout, 0, 1);
  f.Vec<3>(n, cp, "offset", &c->offset_B, -5, 5);
}

void ParseAppearance(Fields& f, const YAML::Node& n, engine::AppearanceSpec* a) {
  const std::string ap = "appearance";
  f.r().RequireMap(n, ap, {"ground", "light", "sun_direction", "haze", "glare", "image_noise", "blur"});
  a->ground = f.Enum(n, ap, "ground", {"grass", "asphalt", "water"}, a->ground);
  f.Num(n, ap, "light", &a->light, 0.05, 3);
  f.Vec<3>(n, ap, "sun_direction", &a->sun_direction, -1, 1);
  if (a->sun_direction.z() <= 0) f.r().FailAt("appearance.sun_direction[2]", common::FormatValue(a->sun_direction.z()), "must be > 0 (the sun above the horizon)");
  f.Num(n, ap, "haze", &a->haze, 0, 1);
  f.Num(n, ap, "glare", &a->glare, 0, 1);
  f.Num(n, ap, "image_noise", &a->image_noise, 0, 64);
  f.Num(n, ap, "blur", &a->blur, 0, 10);
}

void ParseSensors(Fields& f, const YAML::Node& n, engine::SensorSpec* s) {
  f.r().RequireMap(n, "sensors", {"rangefinder", "velocity_noise", "rate_noise"});
  if (const YAML::Node r = n["rangefinder"]) {
    f.r().RequireMap(r, "sensors.rangefinder", {"min_range", "max_range", "noise"});
    f.Num(r, "sensors.rangefinder", "min_range", &s->rangefinder.min_range, 0, 10);
    f.Num(r, "sensors.rangefinder", "max_range", &s->rangefinder.max_range, 0.5, 1000);
    f.Num(r, "sensors.rangefinder", "noise", &s->rangefinder.noise_std, 0, 5);
    if (s->rangefinder.min_range >= s->rangefinder.max_range)
      f.r().FailAt("sensors.rangefinder.min_range", common::FormatValue(s->rangefinder.min_range), "must be < max_range");
  }
  f.Num(n, "sensors", "velocity_noise", &s->velocity_noise, 0, 10);
  f.Num(n, "sensors", "rate_noise", &s->rate_noise, 0, 10);
}

void ParseTask(Fields& f, const YAML::Node& n, engine::EpisodeSpec* e) {
  const std::string tp = "task";
  f.r().RequireMap(n, tp, {"time_limit", "descent_rate", "pilot_rate", "max_tilt_deg", "end_on_target_lost", "blind_height",
                           "observation", "success", "normalisation"});
  f.Num(n, tp, "time_limit", &e->time_limit, 0.1, 3600);
  f.Num(n, tp, "descent_rate", &e->descent_rate, 0, 5);
  f.Num(n, tp, "pilot_rate", &e->pilot_rate, 1, 1000);
  f.Num(n, tp, "max_tilt_deg", &e->max_tilt_deg, 1, 45);
  f.Bool(n, tp, "end_on_target_lost", &e->end_on_target_lost);
  f.Num(n, tp, "blind_height", &e->blind_height, 0, 100);
  e->observation = f.Enum(n, tp, "observation", {"paper", "extended", "estimated"}, e->observation);
  if (const YAML::Node s = n["success"]) {
    const std::string sp = "task.success";
    f.r().RequireMap(s, sp, {"radius", "max_vertical_speed", "max_horizontal_speed", "max_tilt_deg"});
    f.Num(s, sp, "radius", &e->success_radius, 0.01, 100, true);
    f.Num(s, sp, "max_vertical_speed", &e->max_vertical_speed, 0.01, 20, true);
    f.Num(s, sp, "max_horizontal_speed", &e->max_horizontal_speed, 0.01, 20, true);
    f.Num(s, sp, "max_tilt_deg", &e->max_tilt_at_touchdown_deg, 0.1, 90, true);
  }
  if (const YAML::Node s = n["normalisation"]) {
    const std::string sp = "task.normalisation";
    f.r().RequireMap(s, sp, {"height", "velocity", "rate", "angle_deg"});
    f.Num(s, sp, "height", &e->norm_height, 0.1, 1000, true);
    f.Num(s, sp, "velocity", &e->norm_velocity, 0.1, 100, true);
    f.Num(s, sp, "rate", &e->norm_rate, 0.1, 100, true);
    f.Num(s, sp, "angle_deg", &e->norm_angle_deg, 1, 90);
  }
}

}  // namespace

engine::Scenario ParseScenario(const ConcreteScenario& c) {
  common::YamlReader reader(c.source, &c.origins);
  Fields f(&reader);
  const YAML::Node& doc = c.tree;
  reader.RequireMap(doc, "", {"name", "description", "seed", "episode", "uavs", "carrier", "wind", "camera", "appearance", "sensors", "task"});
  Scenario s;
  s.seed = c.seed;
  s.episode = c.episode;
  s.name = reader.String(reader.Required(doc, "", "name"), "name");
  if (const YAML::Node d = doc["description"]) reader.String(d, "description");
  const fs::path base = fs::path(c.source).parent_path();
  const YAML::Node uavs = reader.Required(doc, "", "uavs");
  if (!uavs.IsSequence() || uavs.size() == 0 || uavs.size() > 64)
    reader.Fail(uavs, "uavs", common::Describe(uavs), "must be a list of 1 to 64 UAVs");
  ModelCache models;
  for (size_t i = 0; i < uavs.size(); ++i) {
    engine::UavSpec u;
    ParseUav(f, uavs[i], "uavs[" + std::to_string(i) + "]", base, &models, &u);
    s.uavs.push_back(std::move(u));
  }
  // Bodies that overlap at the start are thrown apart by the contact solver (a runaway state): keep
  // the spheres around their collision boxes (arm_length x arm_length x 0.3 arm_length) apart.
  auto reach = [](const engine::UavSpec& u) { return 1.45 * u.model->params.arm_length; };
  for (size_t j = 1; j < s.uavs.size(); ++j)
    for (size_t i = 0; i < j; ++i)
      if (const double gap = reach(s.uavs[i]) + reach(s.uavs[j]); (s.uavs[j].position - s.uavs[i].position).norm() < gap)
        reader.FailAt("uavs[" + std::to_string(j) + "].position", common::FormatValue(s.uavs[j].position.x()) + ", " +
                          common::FormatValue(s.uavs[j].position.y()) + ", " + common::FormatValue(s.uavs[j].position.z()),
                      "is within " + common::FormatValue(gap) + " m of uavs[" + std::to_string(i) +
                          "].position (the two would start inside each other)");
  ParseCarrier(f, reader.Required(doc, "", "carrier"), &s.carrier);
  if (const YAML::Node w = doc["wind"]) ParseWind(f, w, &s.wind);
  if (const YAML::Node cam = doc["camera"]) ParseCamera(f, cam, &s.camera);
  else ParseCamera(f, YAML::Node(YAML::NodeType::Map), &s.camera);
  if (const YAML::Node app = doc["appearance"]) ParseAppearance(f, app, &s.appearance);
  if (const YAML::Node sen = doc["sensors"]) ParseSensors(f, sen, &s.sensors);
  if (const YAML::Node t = doc["task"]) ParseTask(f, t, &s.episode_spec);
  return s;
}

std::uint64_t SpecEpisode(const ScenarioSpec& spec) {
  const YAML::Node e = spec.tree["episode"];
  if (!e) return 0;
  double v = -1;
  if (!e.IsScalar() || !common::ParseDouble(e.Scalar(), &v) || v < 0 || v != std::floor(v) || v > 9.0e15)
    throw common::InputError(spec.origins.at("episode").where + ": episode (" + common::Describe(e) + ") must be an integer >= 0");
  return static_cast<std::uint64_t>(v);
}

engine::Scenario LoadScenario(const std::string& path, std::optional<std::uint64_t> seed,
                              std::optional<std::uint64_t> episode) {
  const ScenarioSpec spec = LoadScenarioSpec(path);
  return ParseScenario(Sample(spec, seed.value_or(spec.seed), episode.value_or(SpecEpisode(spec))));
}

CheckReport CheckScenario(const ScenarioSpec& spec, int random_draws) {
  CheckReport report;
  // Count distributions and the most options any choice has.
  int max_options = 1;
  std::function<void(const YAML::Node&)> count = [&](const YAML::Node& n) {
    if (IsDistribution(n)) {
      ++report.distributions;
      if (n["choice"] && n["choice"].IsSequence()) max_options = std::max<int>(max_options, n["choice"].size());
      if (n["choice"] && n["choice"].IsSequence())
        for (const auto& o : n["choice"]) count(o);
      return;
    }
    if (n.IsMap())
      for (const auto& kv : n) count(kv.second);
    if (n.IsSequence())
      for (const auto& e : n) count(e);
  };
  count(spec.tree);
  SpecEpisode(spec);
  ParseScenario(Sample(spec, spec.seed, 0, SampleMode::kLow));
  ParseScenario(Sample(spec, spec.seed, 0, SampleMode::kHigh));
  report.corners = 2;
  for (int i = 0; i < max_options; ++i, ++report.corners) ParseScenario(Sample(spec, spec.seed, 0, SampleMode::kPick, i));
  for (int e = 0; e < random_draws; ++e, ++report.random) ParseScenario(Sample(spec, spec.seed, e));
  return report;
}

}  // namespace alight::scenarios
